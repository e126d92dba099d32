import { describe, expect, it } from 'vitest';
import { decodeDataUri } from '../../src/io/gltf';
import { loadModelFile, parseModelFile } from '../../src/io/load';
import { Bytes, expectLoadError, text, triples } from './helpers';

const s3 = 1 / Math.sqrt(3);
/** Binary payload, in bufferView order (each piece a multiple of 4 bytes). */
const PIECES: { data: Float32Array | Uint16Array; type: string; componentType: number; count: number }[] = [
  { data: new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]), type: 'VEC3', componentType: 5126, count: 3 }, // 0 triangle POSITION
  { data: new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1]), type: 'VEC3', componentType: 5126, count: 3 }, // 1 triangle NORMAL
  { data: new Uint16Array([0, 1, 2, 0]), type: 'SCALAR', componentType: 5123, count: 3 }, //                2 indices (padded)
  { data: new Float32Array([1, 0, 0, 0, 1, 0, 0, 0, 1]), type: 'VEC3', componentType: 5126, count: 3 }, // 3 slanted POSITION
  { data: new Float32Array([s3, s3, s3, s3, s3, s3, s3, s3, s3]), type: 'VEC3', componentType: 5126, count: 3 }, // 4 NORMAL
  { data: new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0]), type: 'VEC3', componentType: 5126, count: 4 }, // 5 quad POSITION
  { data: new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1]), type: 'VEC3', componentType: 5126, count: 4 }, // 6 NORMAL
];

function payload(): { bin: Uint8Array; bufferViews: object[]; accessors: object[] } {
  const b = new Bytes();
  const bufferViews: object[] = [];
  const accessors: object[] = [];
  PIECES.forEach((p, i) => {
    bufferViews.push({ buffer: 0, byteOffset: b.length, byteLength: p.data.byteLength });
    b.bytes(new Uint8Array(p.data.buffer));
    accessors.push({ bufferView: i, componentType: p.componentType, type: p.type, count: p.count });
  });
  return { bin: b.done(), bufferViews, accessors };
}

/** Four instances: translated, child of a non-uniform scale, mirrored, and a strip + points mesh. */
function sceneJson(buffer: object, bufferViews: object[], accessors: object[]): Record<string, unknown> {
  return {
    asset: { version: '2.0', generator: 'octosort test' },
    scene: 0,
    scenes: [{ nodes: [0, 1, 3, 4] }],
    nodes: [
      { mesh: 0, translation: [10, 0, 0] },
      { scale: [2, 1, 1], children: [2] },
      { mesh: 1, translation: [0, 0, 5] },
      { mesh: 0, scale: [-1, 1, 1] },
      { mesh: 2 },
    ],
    meshes: [
      { name: 'tri', primitives: [{ attributes: { POSITION: 0, NORMAL: 1 }, indices: 2 }] },
      { name: 'slanted', primitives: [{ attributes: { POSITION: 3, NORMAL: 4 } }] },
      { name: 'mixed', primitives: [{ attributes: { POSITION: 0 }, mode: 0 }, { attributes: { POSITION: 5, NORMAL: 6 }, mode: 5 }] },
    ],
    buffers: [buffer],
    bufferViews,
    accessors,
  };
}

function gltfJsonFile(): Uint8Array {
  const { bin, bufferViews, accessors } = payload();
  const uri = `data:application/octet-stream;base64,${Buffer.from(bin).toString('base64')}`;
  return text(JSON.stringify(sceneJson({ uri, byteLength: bin.length }, bufferViews, accessors)));
}

function glb(json: object, bin?: Uint8Array): Uint8Array {
  let jsonText = JSON.stringify(json);
  while (jsonText.length % 4) jsonText += ' ';
  const b = new Bytes().ascii('glTF').u32(2).u32(0).u32(jsonText.length).ascii('JSON').ascii(jsonText);
  if (bin) {
    const padded = new Uint8Array(Math.ceil(bin.length / 4) * 4);
    padded.set(bin);
    b.u32(padded.length).ascii('BIN\0').bytes(padded);
  }
  const out = b.done();
  new DataView(out.buffer).setUint32(8, out.length, true);
  return out;
}

function glbFile(): Uint8Array {
  const { bin, bufferViews, accessors } = payload();
  return glb(sceneJson({ byteLength: bin.length }, bufferViews, accessors), bin);
}

const EXPECTED_POSITIONS = [
  [10, 0, 0], [11, 0, 0], [10, 1, 0], //   translated by 10 in x
  [2, 0, 5], [0, 1, 5], [0, 0, 6], //      local +5 z, then the parent's x2 in x
  [0, 0, 0], [-1, 0, 0], [0, 1, 0], //     mirrored in x
  [0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], // the strip (the points primitive is skipped)
];
// Mirrored triangle: two corners swapped to keep counter-clockwise front faces. Strip:
// triangle 1 is (v1, v3, v2) per the glTF rule.
const EXPECTED_TRIANGLES = [[0, 1, 2], [3, 4, 5], [6, 8, 7], [9, 10, 11], [10, 12, 11]];

function normalised(v: number[]): number[] {
  const l = Math.hypot(...v);
  return v.map((x) => x / l);
}

function checkBaked(raw: Awaited<ReturnType<typeof parseModelFile>>): void {
  expect(triples(raw.positions)).toEqual(EXPECTED_POSITIONS);
  expect(triples(raw.indices ?? [])).toEqual(EXPECTED_TRIANGLES);
  const n = triples(raw.normals ?? []).map(normalised);
  expect(n.length).toBe(13);
  for (const i of [0, 1, 2, 6, 7, 8, 9, 10, 11, 12]) n[i].forEach((x, a) => expect(x).toBeCloseTo([0, 0, 1][a], 6));
  // Normals go by the inverse-transpose: scaling x by 2 halves the normal's x, so (1,1,1)
  // becomes (1,2,2)/3, not (2,1,1)/sqrt(6) as transforming it like a position would.
  for (const i of [3, 4, 5]) n[i].forEach((x, a) => expect(x).toBeCloseTo([1 / 3, 2 / 3, 2 / 3][a], 6));
}

describe('glTF', () => {
  it('bakes node transforms of a .gltf with a data: URI buffer and merges its triangle primitives', async () => {
    checkBaked(await parseModelFile('scene.gltf', gltfJsonFile()));
  });

  it('reads the same scene from a GLB', async () => {
    checkBaked(await parseModelFile('scene.glb', glbFile()));
  });

  it('loads both as Models, keeping the file normals', async () => {
    const a = await loadModelFile('scene.gltf', gltfJsonFile());
    const b = await loadModelFile('scene.glb', glbFile());
    expect(a.mesh.indices.length / 3).toBe(5);
    expect(a.report.normalsComputed).toBe(false);
    expect(Array.from(b.mesh.positions)).toEqual(Array.from(a.mesh.positions));
    expect(b.source).toBe('scene.glb');
    expect(b.name).toBe('scene');
  });

  it('reads a GLB from an unaligned view (Node Buffers are often pooled at odd offsets)', async () => {
    const file = glbFile();
    const backing = new Uint8Array(file.length + 1);
    backing.set(file, 1);
    const raw = await parseModelFile('odd.glb', backing.subarray(1));
    expect(triples(raw.indices ?? [])).toEqual(EXPECTED_TRIANGLES);
  });

  it('names what is wrong with a malformed GLB', async () => {
    const good = glbFile();
    const withVersion = good.slice();
    new DataView(withVersion.buffer).setUint32(4, 1, true);
    await expectLoadError(loadModelFile('v1.glb', withVersion), 'v1.glb: GLB version is 1; only glTF 2.0 (GLB version 2) is supported');
    await expectLoadError(loadModelFile('cut.glb', good.subarray(0, 100)), `cut.glb: GLB header says ${good.length} bytes but the file has 100 (truncated?)`);
    await expectLoadError(loadModelFile('tiny.glb', text('glTF')), 'tiny.glb: GLB is 4 bytes, too short for its 12-byte header and first chunk header');
    const longJson = good.slice();
    new DataView(longJson.buffer).setUint32(12, 1 << 20, true);
    await expectLoadError(loadModelFile('j.glb', longJson), /j\.glb: GLB JSON chunk declares 1048576 bytes but only \d+ follow/);
    const badJson = glb({ asset: { version: '2.0' } });
    badJson[20] = 0x5b; // '[' turns '{"asset"...' into invalid JSON
    await expectLoadError(loadModelFile('bad.glb', badJson), /bad\.glb: invalid glTF JSON: /);
  });

  it('names bad buffers, views and accessors instead of throwing RangeErrors', async () => {
    const { bin, bufferViews, accessors } = payload();
    const tooMany = structuredClone(accessors) as { count: number }[];
    tooMany[0].count = 1000;
    await expectLoadError(
      loadModelFile('acc.glb', glb(sceneJson({ byteLength: bin.length }, bufferViews, tooMany), bin)),
      'acc.glb: accessors[0].count is 1000: read from byteOffset 0 it runs 11964 bytes past the end of bufferViews[0] (36 bytes)',
    );
    await expectLoadError(
      loadModelFile('buf.glb', glb(sceneJson({ byteLength: bin.length + 100 }, bufferViews, accessors), bin)),
      `buf.glb: buffers[0].byteLength is ${bin.length + 100} but the buffer holds ${bin.length} bytes`,
    );
    await expectLoadError(
      loadModelFile('ext.gltf', text(JSON.stringify(sceneJson({ uri: 'scene.bin', byteLength: bin.length }, bufferViews, accessors)))),
      "ext.gltf: buffers[0].uri refers to the external file 'scene.bin'; use a .glb or a .gltf with embedded data: URIs",
    );
    const badIndex = structuredClone(PIECES[2].data) as Uint16Array;
    badIndex[2] = 9;
    const b2 = bin.slice();
    new Uint8Array(b2.buffer, 72, 8).set(new Uint8Array(badIndex.buffer));
    await expectLoadError(loadModelFile('idx.glb', glb(sceneJson({ byteLength: bin.length }, bufferViews, accessors), b2)), "idx.glb: mesh 'tri' primitive 0: index 9 outside its 3 vertices");
    await expectLoadError(loadModelFile('v1.gltf', text('{"asset":{"version":"1.0"}}')), 'v1.gltf: glTF version 1.0; only 2.x is supported');
    await expectLoadError(loadModelFile('no.gltf', text('{"meshes":[]}')), "no.gltf: glTF JSON has no 'asset.version' (is it glTF?)");
  });

  it('rejects a glTF that holds only points', async () => {
    const { bin, bufferViews, accessors } = payload();
    const json = sceneJson({ byteLength: bin.length }, bufferViews, accessors);
    json.scenes = [{ nodes: [4] }];
    (json.meshes as { primitives: unknown[] }[])[2].primitives.pop();
    await expectLoadError(loadModelFile('pts.glb', glb(json, bin)), 'pts.glb: glTF has no triangles to draw (1 primitives are points or lines, or have no POSITION)');
  });

  it('converts triangle fans', async () => {
    const { bin, bufferViews, accessors } = payload();
    const json = sceneJson({ byteLength: bin.length }, bufferViews, accessors);
    (json.meshes as { primitives: { mode?: number }[] }[])[2].primitives[1].mode = 6;
    const raw = await parseModelFile('fan.glb', glb(json, bin));
    // Fan triangle i is (v[i+1], v[i+2], v[0]).
    expect(triples(raw.indices ?? []).slice(3)).toEqual([[10, 11, 9], [11, 12, 9]]);
  });

  it('dequantises normalized int16 positions (KHR_mesh_quantization), interleaved with a byteStride', async () => {
    const b = new Bytes();
    for (const v of [[0, 0, 0], [32767, 0, 0], [0, 32767, 0]]) { for (const x of v) b.u16(x & 0xffff); b.u16(0); }
    const bin = b.done();
    const json = {
      asset: { version: '2.0' }, extensionsUsed: ['KHR_mesh_quantization'], extensionsRequired: ['KHR_mesh_quantization'],
      scenes: [{ nodes: [0] }], nodes: [{ mesh: 0, scale: [4, 4, 4] }],
      meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }],
      buffers: [{ byteLength: bin.length }], bufferViews: [{ buffer: 0, byteLength: bin.length, byteStride: 8 }],
      accessors: [{ bufferView: 0, componentType: 5122, normalized: true, type: 'VEC3', count: 3 }],
    };
    const raw = await parseModelFile('q.glb', glb(json, bin));
    expect(triples(raw.positions)).toEqual([[0, 0, 0], [4, 0, 0], [0, 4, 0]]);
    expect(raw.normals).toBeUndefined();
  });

  it('decodes data: URIs', () => {
    expect(Array.from(decodeDataUri('data:application/octet-stream;base64,AAEC/w=='))).toEqual([0, 1, 2, 255]);
    expect(() => decodeDataUri('data:text/plain,hello')).toThrow(/only base64/);
    expect(() => decodeDataUri('data:;base64,@@@')).toThrow(/not valid base64/);
  });
});
