// Baking a glTF scene: what is kept (nodes, transforms, names, materials, several meshes, a
// mesh shared by two nodes), what is refused (skins, morph targets, animation), and that other
// software reads the result: the Khronos validator finds no errors, three's GLTFLoader
// without any plugin opens it as plain meshes.
import { Document, Primitive, WebIO, type Accessor, type Node as GltfNode } from '@gltf-transform/core';
import { EXTMeshoptCompression } from '@gltf-transform/extensions';
import validator from 'gltf-validator';
import { MeshoptDecoder } from 'meshoptimizer';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { Mesh as ThreeMesh, Object3D } from 'three';
import { beforeAll, describe, expect, it } from 'vitest';
import { computeBounds } from '../../src/core/mesh';
import { buildFixedOrders, OUTSIDE_ORDER_COUNT } from '../../src/core/orders';
import { triangleCentroids } from '../../src/core/sort/triangle-keys';
import { checkOrders, keyTolerance, OCTANT_SIGNS, OUTSIDE_SIGNS } from '../../src/io/baked/check';
import { OctosortFixedOrders, OCTOSORT_FIXED_ORDERS, type BakedOrders } from '../../src/io/baked/extension';
import { bakeModelFile } from '../../src/io/baked/write';
import { loadModelFile } from '../../src/io/load';
import { expectLoadError } from './helpers';

/** A wavy n x n grid (few key ties), as positions and TRIANGLES indices. */
function grid(n: number, lift: number): { positions: Float32Array<ArrayBuffer>; indices: Uint16Array<ArrayBuffer> } {
  const positions: number[] = [];
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) positions.push(i / n, j / n, lift + 0.1 * Math.sin(i + 2 * j));
  const indices: number[] = [];
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      indices.push(a, b, d, a, d, c);
    }
  }
  return { positions: Float32Array.from(positions), indices: Uint16Array.from(indices) };
}

/**
 * root (translated) -> a (rotated, scaled: mesh 'panels', two primitives, two materials)
 *                   -> b (mesh 'panels' again)
 * c (mesh 'strip': a non-indexed triangle list, plus a points primitive)
 */
function sceneDocument(extra?: (doc: Document, nodes: GltfNode[]) => void): Document {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const acc = (type: 'VEC3' | 'SCALAR', array: Float32Array<ArrayBuffer> | Uint16Array<ArrayBuffer>) => doc.createAccessor().setType(type).setArray(array).setBuffer(buffer);
  const red = doc.createMaterial('red').setBaseColorFactor([1, 0, 0, 0.5]).setAlphaMode('BLEND').setDoubleSided(true);
  const blue = doc.createMaterial('blue').setBaseColorFactor([0, 0, 1, 0.25]).setAlphaMode('BLEND');
  const g1 = grid(6, 0), g2 = grid(5, 0.3);
  const panels = doc.createMesh('panels')
    .addPrimitive(doc.createPrimitive().setAttribute('POSITION', acc('VEC3', g1.positions)).setIndices(acc('SCALAR', g1.indices)).setMaterial(red))
    .addPrimitive(doc.createPrimitive().setAttribute('POSITION', acc('VEC3', g2.positions)).setIndices(acc('SCALAR', g2.indices)).setMaterial(blue));
  const g3 = grid(4, -0.2);
  const soup = new Float32Array(g3.indices.length * 3);
  g3.indices.forEach((v, i) => soup.set(g3.positions.subarray(v * 3, v * 3 + 3), i * 3));
  const strip = doc.createMesh('strip')
    .addPrimitive(doc.createPrimitive().setAttribute('POSITION', acc('VEC3', soup)).setMaterial(red))
    .addPrimitive(doc.createPrimitive().setMode(Primitive.Mode.POINTS).setAttribute('POSITION', acc('VEC3', g3.positions)));
  const a = doc.createNode('a').setMesh(panels).setRotation([0, Math.SQRT1_2, 0, Math.SQRT1_2]).setScale([2, 2, 2]);
  const b = doc.createNode('b').setMesh(panels).setTranslation([3, 0, 0]);
  const root = doc.createNode('root').setTranslation([1, 2, 3]).addChild(a).addChild(b);
  const c = doc.createNode('c').setMesh(strip).setTranslation([0, -2, 0]);
  doc.createScene('scene').addChild(root).addChild(c);
  extra?.(doc, [root, a, b, c]);
  return doc;
}

const writeGlb = (doc: Document) => new WebIO().writeBinary(doc);
const readBaked = async (glb: Uint8Array) => {
  await MeshoptDecoder.ready;
  return new WebIO().registerExtensions([OctosortFixedOrders, EXTMeshoptCompression]).registerDependencies({ 'meshopt.decoder': MeshoptDecoder }).readBinary(glb);
};

async function validate(glb: Uint8Array) {
  const report = await validator.validateBytes(glb, { maxIssues: 100 });
  return report.issues;
}

describe('baking a glTF scene', () => {
  let input: Uint8Array;
  let plain: Uint8Array;
  let packed: Uint8Array;
  beforeAll(async () => {
    input = await writeGlb(sceneDocument());
    plain = (await bakeModelFile('scene.glb', input)).glb;
    packed = (await bakeModelFile('scene.glb', input, { compress: 'meshopt' })).glb;
  });

  it('keeps nodes, transforms, names, materials and the shared mesh', async () => {
    for (const glb of [plain, packed]) {
      const before = await new WebIO().readBinary(input);
      const after = await readBaked(glb);
      const nodes = (d: Document) => d.getRoot().listNodes().map((n) => ({
        name: n.getName(), t: n.getTranslation(), r: n.getRotation(), s: n.getScale(),
        children: n.listChildren().map((c) => c.getName()), mesh: n.getMesh()?.getName() ?? null,
      }));
      expect(nodes(after)).toEqual(nodes(before));
      expect(after.getRoot().listMeshes().map((m) => m.getName())).toEqual(['panels', 'strip']);
      // Shared, not copied: both nodes draw the same mesh object.
      const byName = (name: string) => after.getRoot().listNodes().find((n) => n.getName() === name)!;
      expect(byName('a').getMesh()).not.toBeNull();
      expect(byName('a').getMesh()).toBe(byName('b').getMesh());
      const materials = (d: Document) => d.getRoot().listMeshes().flatMap((m) => m.listPrimitives().map((p) => {
        const mat = p.getMaterial();
        return mat && { name: mat.getName(), color: mat.getBaseColorFactor(), alpha: mat.getAlphaMode(), doubleSided: mat.getDoubleSided() };
      }));
      expect(materials(after)).toEqual(materials(before));
      const modes = after.getRoot().listMeshes().flatMap((m) => m.listPrimitives().map((p) => p.getMode()));
      expect(modes).toEqual([Primitive.Mode.TRIANGLES, Primitive.Mode.TRIANGLES, Primitive.Mode.TRIANGLES, Primitive.Mode.POINTS]);
    }
  });

  it('gives every triangle primitive its own orders (4 + 9 stored, mirrored), valid in its own space', async () => {
    for (const glb of [plain, packed]) {
      const doc = await readBaked(glb);
      let checked = 0;
      for (const mesh of doc.getRoot().listMeshes()) {
        for (const primitive of mesh.listPrimitives()) {
          const orders = primitive.getExtension<BakedOrders>(OCTOSORT_FIXED_ORDERS);
          if (primitive.getMode() === Primitive.Mode.POINTS) { expect(orders).toBeNull(); continue; }
          expect(orders).not.toBeNull();
          const positions = primitive.getAttribute('POSITION')!.getArray() as Float32Array;
          const indices = Uint32Array.from(primitive.getIndices()!.getArray()!);
          const local = { positions, indices, normals: new Float32Array(0), bounds: computeBounds(positions) };
          const values = (list: Accessor[]) => list.map((a, i) => ({ name: `order ${i}`, values: a.getArray()! }));
          expect(orders!.getMirrored()).toBe(true);
          expect(orders!.listOctants()).toHaveLength(4);
          expect(orders!.listOutside()).toHaveLength(OUTSIDE_ORDER_COUNT / 2);
          expect(checkOrders(local, values(orders!.listOctants()), OCTANT_SIGNS.slice(0, 4), keyTolerance(local))).toBeNull();
          expect(checkOrders(local, values(orders!.listOutside()), OUTSIDE_SIGNS.slice(0, 9), keyTolerance(local))).toBeNull();
          checked++;
        }
      }
      expect(checked).toBe(3);
    }
  });

  it('loads in octosort as the same merged mesh; a rotated node makes octosort build the orders', async () => {
    const unbaked = await loadModelFile('scene.glb', input);
    const notices: string[] = [];
    const baked = await loadModelFile('scene.glb', plain, { onNotice: (m) => notices.push(m) });
    expect(baked.mesh.indices).toEqual(unbaked.mesh.indices);
    expect(baked.mesh.positions).toEqual(unbaked.mesh.positions);
    expect(notices).toHaveLength(1);
    expect(notices[0]).toMatch(/node 'a' rotates, mirrors or scales mesh 'panels' primitive 0 unevenly/);
    expect(baked.fixedOrders).toBeUndefined();
  });

  it('merges the orders of several moved and evenly scaled primitives into the merged mesh\'s', async () => {
    const moved = await writeGlb(sceneDocument((_, [, a]) => { a.setRotation([0, 0, 0, 1]); }));
    const notices: string[] = [];
    for (const compress of ['none', 'meshopt'] as const) {
      const glb = (await bakeModelFile('scene.glb', moved, { compress })).glb;
      const model = await loadModelFile('scene.glb', glb, { onNotice: (m) => notices.push(m) });
      expect(notices).toEqual([]);
      expect(model.fixedOrders && model.outsideOrders, 'orders from the file').toBeTruthy();
      // Orders of the merged mesh: rank by rank the keys of a fresh build (ties may differ),
      // i.e. valid back-to-front orders of all 5 primitives' triangles together.
      const built = buildFixedOrders(model.mesh);
      const T = model.mesh.indices.length / 3;
      const c = triangleCentroids(model.mesh);
      for (let o = 0; o < 8; o++) {
        const s = OCTANT_SIGNS[o];
        const key = (t: number) => s[0] * c[t * 3] + s[1] * c[t * 3 + 1] + s[2] * c[t * 3 + 2];
        let worst = 0;
        for (let r = 0; r < T; r++) worst = Math.max(worst, Math.abs(key(model.fixedOrders!.triangleOrder[o][r]) - key(built.triangleOrder[o][r])));
        expect(worst, `octant ${o}`).toBeLessThan(1e-6);
      }
      const values = Array.from({ length: 8 }, (_, o) => ({ name: `octant ${o}`, values: model.fixedOrders!.triangleOrder[o] }));
      expect(checkOrders(model.mesh, values, OCTANT_SIGNS, keyTolerance(model.mesh))).toBeNull();
      expect(model.outsideOrders!.indices.length).toBe(OUTSIDE_ORDER_COUNT * 3 * T);
    }
  });

  it('passes the Khronos validator with no errors, plain and meshopt', async () => {
    for (const glb of [plain, packed]) {
      const issues = await validate(glb);
      expect(issues.messages.filter((m) => m.severity === 0), JSON.stringify(issues.messages.slice(0, 5))).toEqual([]);
      expect(issues.numErrors).toBe(0);
    }
  });

  it('opens in three.js GLTFLoader, with no octosort plugin, as plain meshes (meshopt: with three\'s own meshopt decoder)', async () => {
    const doc = await readBaked(plain);
    const expected = doc.getRoot().listMeshes()[0].listPrimitives()[0].getIndices()!.getCount();
    for (const glb of [plain, packed]) {
      const ab = glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer;
      await MeshoptDecoder.ready;
      const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder);
      const gltf = await new Promise<{ scene: Object3D }>((resolve, reject) => loader.parse(ab, '', resolve, reject));
      const meshes: ThreeMesh[] = [];
      gltf.scene.traverse((o) => { if ((o as ThreeMesh).isMesh) meshes.push(o as ThreeMesh); });
      // panels (2 primitives) on two nodes + strip's triangles; the points primitive is a Points object.
      expect(meshes).toHaveLength(5);
      expect(meshes.map((m) => m.geometry.index?.count)).toContain(expected);
      for (const m of meshes) expect(m.geometry.getAttribute('position').count).toBeGreaterThan(0);
    }
  });
});

describe('a .gltf with an external texture', () => {
  it('bakes without the image it could not read, says so, and stays valid', async () => {
    const doc = sceneDocument((d) => {
      const texture = d.createTexture('albedo').setURI('albedo.png').setMimeType('image/png').setImage(new Uint8Array([137, 80, 78, 71]));
      d.getRoot().listMaterials()[0].setBaseColorTexture(texture);
    });
    const { json, resources } = await new WebIO().writeJSON(doc);
    // One .gltf file: the buffer embedded as a data: URI, the image left outside.
    for (const b of json.buffers ?? []) b.uri = `data:application/octet-stream;base64,${Buffer.from(resources[b.uri!]).toString('base64')}`;
    const { glb, report } = await bakeModelFile('scene.gltf', new TextEncoder().encode(JSON.stringify(json)));
    expect(report.warnings.join('\n')).toMatch(/texture 'albedo' refers to an external image that was not read; left out/);
    const issues = await validate(glb);
    expect(issues.numErrors, JSON.stringify(issues.messages.filter((m) => m.severity === 0))).toBe(0);
    const baked = await readBaked(glb);
    expect(baked.getRoot().listTextures()).toHaveLength(0);
    expect(baked.getRoot().listMaterials().map((m) => m.getName())).toEqual(['red', 'blue']);
  });
});

describe('a glTF of one primitive on one node', () => {
  const single = (place: (n: GltfNode) => void) => {
    const doc = new Document();
    const buffer = doc.createBuffer();
    const g = grid(8, 0);
    const mesh = doc.createMesh('one').addPrimitive(doc.createPrimitive()
      .setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(g.positions).setBuffer(buffer))
      .setIndices(doc.createAccessor().setType('SCALAR').setArray(g.indices).setBuffer(buffer)));
    const node = doc.createNode('n').setMesh(mesh);
    place(node);
    doc.createScene().addChild(node);
    return writeGlb(doc);
  };

  it('moved and evenly scaled: octosort uses the stored orders (keys keep their order)', async () => {
    const baked = (await bakeModelFile('one.glb', await single((n) => n.setTranslation([5, -3, 2]).setScale([3, 3, 3])))).glb;
    const notices: string[] = [];
    const model = await loadModelFile('one.glb', baked, { onNotice: (m) => notices.push(m) });
    expect(notices).toEqual([]);
    expect(model.fixedOrders).toBeDefined();
    expect(model.outsideOrders).toBeDefined();
  });

  it('rotated: the stored orders are the primitive\'s, not the flattened mesh\'s, so octosort builds its own', async () => {
    const baked = (await bakeModelFile('one.glb', await single((n) => n.setRotation([0, 0, Math.SQRT1_2, Math.SQRT1_2])))).glb;
    const notices: string[] = [];
    const model = await loadModelFile('one.glb', baked, { onNotice: (m) => notices.push(m) });
    expect(notices).toHaveLength(1);
    expect(notices[0]).toMatch(/node 'n' rotates, mirrors or scales mesh 'one' primitive 0 unevenly/);
    expect(model.fixedOrders).toBeUndefined();
  });
});

describe('what cannot be baked is refused', () => {
  it('skins', async () => {
    const glb = await writeGlb(sceneDocument((doc, [root, a]) => { a.setSkin(doc.createSkin('rig').addJoint(root)); }));
    await expectLoadError(bakeModelFile('skinned.glb', glb), /skinned\.glb: cannot bake 1 skin\(s\): fixed triangle orders need a static mesh/);
  });

  it('morph targets', async () => {
    const glb = await writeGlb(sceneDocument((doc) => {
      const primitive = doc.getRoot().listMeshes()[0].listPrimitives()[0];
      const n = primitive.getAttribute('POSITION')!.getCount();
      const delta = doc.createAccessor().setType('VEC3').setArray(new Float32Array(n * 3)).setBuffer(doc.getRoot().listBuffers()[0]);
      primitive.addTarget(doc.createPrimitiveTarget().setAttribute('POSITION', delta));
    }));
    await expectLoadError(bakeModelFile('morph.glb', glb), /cannot bake morph targets \(mesh 'panels'\)/);
  });

  it('animation', async () => {
    const glb = await writeGlb(sceneDocument((doc, [, a]) => {
      const buffer = doc.getRoot().listBuffers()[0];
      const sampler = doc.createAnimationSampler()
        .setInput(doc.createAccessor().setType('SCALAR').setArray(new Float32Array([0, 1])).setBuffer(buffer))
        .setOutput(doc.createAccessor().setType('VEC3').setArray(new Float32Array([0, 0, 0, 1, 0, 0])).setBuffer(buffer));
      doc.createAnimation('slide').addSampler(sampler).addChannel(doc.createAnimationChannel().setTargetNode(a).setTargetPath('translation').setSampler(sampler));
    }));
    await expectLoadError(bakeModelFile('moving.glb', glb), /cannot bake 1 animation\(s\)/);
  });
});
