// octosort/three in headless Chromium (SwiftShader) with real three.js r187: the adapter's
// image equals the project's own octosort and peel, three's DoubleSide is measurably worse,
// and the adapter's promises about three's draws and state hold (one call outside the box,
// one program over 100 frames, clip distances off after a frame, no GL error, context loss).
import { describe, expect, it } from 'vitest';
import type { GltfCheckRequest, GltfCheckResult, ShadowCheckResult, ThreeRenderRequest, ThreeRenderResult } from '../../app/three-api';
import type { RenderResult } from '../../app/render-api';
import { coverageMask } from '../../src/core/metrics';
import type { RgbaImage } from '../../src/core/image';
import { insideViews, type ViewSpec } from '../../src/core/view';
import { decodePixels, useRenderPage, useThreePage } from '../support/browser';
import { bakeModelFile } from '../../src/io/baked/write';
import { accessorValues, joinGlb, layersObj, orderAccessor, splitGlb } from '../io/baked-helpers';

const { session } = useRenderPage();
const { page: threePage, call } = useThreePage(session);
const SIZE = 256;
const ALPHA = 0.5;

const renderThree = (r: ThreeRenderRequest) => call<ThreeRenderResult>((api, req: ThreeRenderRequest) => api.render(req), r);

function image(b64: string): RgbaImage {
  return { width: SIZE, height: SIZE, data: decodePixels(b64) } as RgbaImage;
}

/** Share (0..1) of the covered pixels whose largest channel difference exceeds `limit`. */
function shareOver(a: RgbaImage, b: RgbaImage, mask: Uint8Array, limit: number): number {
  let n = 0, over = 0;
  for (let p = 0; p < mask.length; p++) {
    if (!mask[p]) continue;
    n++;
    let worst = 0;
    for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(a.data[p * 4 + c] - b.data[p * 4 + c]));
    if (worst > limit) over++;
  }
  expect(n).toBeGreaterThan(1000); // a comparison that compared something
  return over / n;
}

async function project(method: string, scene: string, view: ViewSpec): Promise<RgbaImage> {
  const r: RenderResult = await session().render({ method, scene, view, width: SIZE, height: SIZE, alpha: ALPHA, background: 'dark', shading: 'position' });
  return image(r.pixels);
}

function request(scene: string, view: ViewSpec, mode: ThreeRenderRequest['mode'], material: ThreeRenderRequest['material'] = 'position'): ThreeRenderRequest {
  return { scene, view, mode, material, width: SIZE, height: SIZE, alpha: ALPHA };
}

describe('octosort/three', () => {
  const cases: Array<{ scene: string; where: 'outside' | 'inside' }> = [
    { scene: 'teapot', where: 'outside' },
    { scene: 'teapot', where: 'inside' },
    { scene: 'sponge', where: 'outside' },
    { scene: 'sponge', where: 'inside' },
  ];
  for (const c of cases) {
    it(`${c.scene} from ${c.where}: equals the project's octosort, within 1/255 of peel on >= 99.9%, three's DoubleSide worse`, async () => {
      const s = session();
      let view: ViewSpec = { kind: 'test', frame: 90 };
      if (c.where === 'inside') {
        // Inside the object's box near its centre, looking along +X through its walls (the
        // teapot's body towards the spout): all eight octants around the camera hold geometry.
        const d = await s.describeScene({ scene: c.scene });
        const m = d.objects[0].modelMatrix;
        const at = (p: [number, number, number]): [number, number, number] => [0, 1, 2].map((r) => m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]) as [number, number, number];
        view = { kind: 'look', eye: at([0.1, 0.05, 0.1]), target: at([1, 0.2, 0.3]) };
      }
      const ours = await renderThree(request(c.scene, view, 'octosort'));
      const double = await renderThree(request(c.scene, view, 'double'));
      const octo = await project('octosort', c.scene, view);
      const peel = await project('peel', c.scene, view);
      const a = image(ours.pixels), d = image(double.pixels);
      const mask = coverageMask([a, octo, peel], [0, 0, 0]);
      const differing = shareOver(a, octo, mask, 0);
      const vsOctosort = shareOver(a, octo, mask, 1);
      const vsPeel = shareOver(a, peel, mask, 1);
      const doubleVsPeel = shareOver(d, peel, mask, 1);
      console.log(`three ${c.scene} ${c.where}: modes ${ours.frameModes} calls ${ours.calls}; >1/255: vs octosort ${(100 * vsOctosort).toFixed(3)}% (any difference: ${(100 * differing).toFixed(3)}%), vs peel ${(100 * vsPeel).toFixed(3)}%, three DoubleSide vs peel ${(100 * doubleVsPeel).toFixed(3)}%`);
      expect(ours.glError).toBe(0);
      expect(ours.frameModes).toEqual([c.where === 'inside' ? 'clipped' : 'outside']);
      // Outside the box: three's own single draw, all triangles once; inside: three's empty draw plus one multi-draw.
      if (c.where === 'outside') expect([ours.calls, ours.triangles]).toEqual([1, ours.meshTriangles]);
      else expect(ours.calls).toBe(2);
      expect(vsOctosort).toBeLessThanOrEqual(0.0001);
      expect(vsPeel).toBeLessThanOrEqual(0.001);
      expect(doubleVsPeel).toBeGreaterThan(vsPeel + 0.005);
      expect(ours.clipEnabled).toEqual([false, false, false, false, false, false]);
      expect(s.errors).toEqual([]);
    });
  }

  it('multiDraw off (a draw per pass) and clip discard (no clip distances) draw the same image', async () => {
    const d = await session().describeScene({ scene: 'sponge' });
    const m = d.objects[0].modelMatrix;
    const view: ViewSpec = { kind: 'look', eye: [m[12] + 0.1 * m[0], m[13] + 0.05 * m[5], m[14] + 0.1 * m[10]], target: [m[12] + m[0], m[13] + 0.2 * m[5], m[14] + 0.3 * m[10]] };
    const base = await renderThree(request('sponge', view, 'octosort'));
    const loop = await renderThree({ ...request('sponge', view, 'octosort'), multiDraw: 'off' });
    const discard = await renderThree({ ...request('sponge', view, 'octosort'), clip: 'discard' });
    expect([base.frameModes, loop.frameModes, discard.frameModes]).toEqual([['clipped'], ['clipped'], ['clipped']]);
    expect(loop.calls).toBeGreaterThan(2);
    for (const r of [loop, discard]) {
      expect(r.glError).toBe(0);
      const a = image(base.pixels), b = image(r.pixels);
      expect(shareOver(a, b, coverageMask([a, b], [0, 0, 0]), 1)).toBe(0);
    }
  });

  it('clip distances cut each octant pass: about one plain draw of fragments (discard: the passes x)', async () => {
    const d = await session().describeScene({ scene: 'teapot' });
    const m = d.objects[0].modelMatrix;
    const view: ViewSpec = { kind: 'look', eye: [m[12] + 0.1 * m[0], m[13] + 0.05 * m[5], m[14] + 0.1 * m[10]], target: [m[12] + m[0], m[13] + 0.2 * m[5], m[14] + 0.3 * m[10]] };
    const fragments = (r: ThreeRenderResult) => {
      const p = decodePixels(r.pixels);
      let n = 0;
      for (let i = 0; i < p.length; i += 4) n += p[i];
      return n;
    };
    const plain = await renderThree(request('teapot', view, 'plain', 'count'));
    const clipped = await renderThree({ ...request('teapot', view, 'octosort', 'count'), rayTest: false });
    const discard = await renderThree({ ...request('teapot', view, 'octosort', 'count'), rayTest: false, clip: 'discard' });
    const kept = await renderThree(request('teapot', view, 'octosort', 'count'));
    const base = fragments(plain);
    console.log(`three teapot inside, fragments over a plain draw's ${base}: clip distances ${(fragments(clipped) / base).toFixed(4)}x, discard ${(fragments(discard) / base).toFixed(3)}x, with the ray test ${(fragments(kept) / base).toFixed(4)}x`);
    expect(clipped.frameModes).toEqual(['clipped']);
    expect(base).toBeGreaterThan(10000);
    expect(fragments(kept)).toBe(base);
    expect(fragments(clipped) / base).toBeLessThan(1.05);
    expect(fragments(discard) / base).toBeGreaterThan(1.5);
  });

  it('Lambert, Phong with a texture and fog, Physical, ShaderMaterial, RawShaderMaterial (GLSL3) and an orthographic camera: compile and draw, no GL error', async () => {
    const r = await call<Array<{ kind: string; modes: string[]; covered: number[]; glError: number }>>((api, size: number) => api.materialsCheck(size), 128);
    console.log(`three materials: ${r.map((x) => `${x.kind} ${x.modes.join('/')} covered ${x.covered.join('/')}`).join('; ')}`);
    expect(r.map((x) => x.kind)).toEqual(['lambert', 'phong+map+fog', 'physical', 'shader', 'raw', 'orthographic']);
    for (const x of r) {
      expect(x.glError).toBe(0);
      expect(x.modes).toEqual(x.kind === 'orthographic' ? ['orthographic', 'orthographic'] : ['clipped', 'outside']);
      for (const c of x.covered) expect(c).toBeGreaterThan(500);
    }
    expect(session().errors).toEqual([]);
  });

  it('keeps one program over 100 frames with a moving camera, inside and outside the box', async () => {
    const d = await session().describeScene({ scene: 'teapot' });
    const inside = insideViews({ objects: d.objects.map((o) => ({ modelMatrix: new Float32Array(o.modelMatrix) })) }, 50, 3);
    const views: ViewSpec[] = [];
    for (let i = 0; i < 50; i++) views.push({ kind: 'test', frame: i * 7 }, inside[i]);
    const r = await call<{ programs: number[]; glError: number; modes: string[] }>((api, arg: { req: ThreeRenderRequest; views: ViewSpec[] }) => api.programsOver(arg.req, arg.views), { req: request('teapot', views[0], 'octosort', 'standard'), views });
    expect(r.glError).toBe(0);
    expect(r.modes).toEqual(expect.arrayContaining(['outside', 'clipped']));
    expect(r.programs.length).toBe(100);
    expect(new Set(r.programs)).toEqual(new Set([r.programs[0]]));
  });

  it('MeshStandardMaterial with a light: no GL error, differs from three\'s unsorted draw where layers overlap', async () => {
    const view: ViewSpec = { kind: 'test', frame: 30 };
    const ours = await renderThree(request('sponge', view, 'octosort', 'standard'));
    const plain = await renderThree(request('sponge', view, 'plain', 'standard'));
    const a = image(ours.pixels), b = image(plain.pixels);
    const mask = coverageMask([a, b], [0, 0, 0]);
    const differs = shareOver(a, b, mask, 2);
    console.log(`three standard sponge: ${(100 * differs).toFixed(2)}% of pixels differ by more than 2/255 from three's unsorted draw`);
    expect(ours.glError).toBe(0);
    expect(differs).toBeGreaterThan(0.05);
    expect(session().errors).toEqual([]);
  });

  it("prepare in the adapter's worker: split teapot (raster-neutral: vertex colours are the sources' own), equals the project's split octosort", async () => {
    const view: ViewSpec = { kind: 'test', frame: 200 };
    const ours = await renderThree({ ...request('teapot', view, 'octosort'), adapterPrepare: 'intersections' });
    const r: RenderResult = await session().render({ method: 'octosort', scene: 'teapot', prepare: 'intersections', view, width: SIZE, height: SIZE, alpha: ALPHA, background: 'dark', shading: 'position' });
    const plain = await renderThree(request('teapot', view, 'octosort'));
    expect(ours.meshTriangles).toBe(r.info.objects[0].triangles);
    expect(ours.meshTriangles).toBeGreaterThan(plain.meshTriangles);
    const a = image(ours.pixels), b = image(r.pixels);
    const mask = coverageMask([a, b], [0, 0, 0]);
    const over = shareOver(a, b, mask, 1);
    console.log(`three split teapot: ${ours.meshTriangles} triangles (unsplit ${plain.meshTriangles}); ${(100 * over).toFixed(3)}% of pixels over 1/255 from the project's split octosort`);
    expect(over).toBeLessThanOrEqual(0.001);
    expect(session().warnings.filter((w) => w.includes('worker'))).toEqual([]);
  });

  it('refuses bad input with a clear message (a non-indexed geometry is indexed and accepted)', async () => {
    const kinds = ['nonindexed', 'noposition', 'points', 'skinned', 'instanced', 'morph', 'transmission', 'multimaterial', 'wireframe', 'raw-glsl1'];
    const messages: Record<string, string | null> = {};
    for (const k of kinds) messages[k] = await call<string | null>((api, kind: string) => api.badInput(kind), k);
    expect(messages.nonindexed).toBeNull();
    expect(messages.noposition).toMatch(/no 'position' attribute/);
    expect(messages.points).toMatch(/not a THREE\.Mesh/);
    expect(messages.skinned).toMatch(/SkinnedMesh/);
    expect(messages.instanced).toMatch(/InstancedMesh is not supported/);
    expect(messages.morph).toMatch(/morph targets/);
    expect(messages.transmission).toMatch(/transmission/);
    expect(messages.multimaterial).toMatch(/several materials/);
    expect(messages.wireframe).toMatch(/wireframe/);
    expect(messages['raw-glsl1']).toMatch(/GLSL3/);
  });

  it('keeps working after context loss and restore', async () => {
    const d = await session().describeScene({ scene: 'sponge' });
    const view = insideViews({ objects: d.objects.map((o) => ({ modelMatrix: new Float32Array(o.modelMatrix) })) }, 1, 7)[0];
    const before = await renderThree(request('sponge', view, 'octosort'));
    await call<void>((api) => api.loseAndRestoreContext());
    const after = await renderThree(request('sponge', view, 'octosort'));
    expect(after.glError).toBe(0);
    expect(after.frameModes).toEqual(['clipped']);
    expect(after.clipEnabled).toEqual([false, false, false, false, false, false]);
    expect(after.pixels).toBe(before.pixels);
    expect(session().errors).toEqual([]);
  });

  it("casts the same shadow as three's own mesh (the shadow pass sees every triangle once), and a real one", async () => {
    const r = await call<ShadowCheckResult>((api, size: number) => api.shadowCheck(size), SIZE);
    expect(r.glError).toBe(0);
    expect(['outside', 'single']).toContain(r.mode); // one draw of a whole order range, no clipped passes
    const [three, ours, bare, caster] = [r.three, r.octosort, r.noShadow, r.footprint].map(image);
    // The receiver's pixels: every pixel the teapot does not cover (grown by one pixel).
    const foot = coverageMask([caster], [0, 0, 0]);
    const receiver = new Uint8Array(foot.length);
    for (let y = 0; y < SIZE; y++) {
      for (let x = 0; x < SIZE; x++) {
        let near = 0;
        for (let dy = -1; dy <= 1; dy++) for (let dx = -1; dx <= 1; dx++) near |= foot[Math.min(SIZE - 1, Math.max(0, y + dy)) * SIZE + Math.min(SIZE - 1, Math.max(0, x + dx))];
        receiver[y * SIZE + x] = near ? 0 : 1;
      }
    }
    const floor = coverageMask([bare], [0, 0, 0]);
    for (let p = 0; p < receiver.length; p++) receiver[p] &= floor[p];
    const shadowed = shareOver(three, bare, receiver, 8);
    const differs = shareOver(ours, three, receiver, 0);
    console.log(`three shadow: ${(100 * shadowed).toFixed(2)}% of the receiver's visible pixels in shadow; octosort's shadow differs from three's on ${(100 * differs).toFixed(4)}%`);
    expect(shadowed).toBeGreaterThan(0.01); // a shadow at all (2.5% of the visible receiver measured)
    expect(differs).toBe(0);
    expect(session().errors).toEqual([]);
  });
});

describe("octosort/three's GLTFLoader plugin (a file baked by octosort bake's code)", () => {
  const insideTeapot = async (): Promise<ViewSpec> => {
    const d = await session().describeScene({ scene: 'teapot' });
    const m = d.objects[0].modelMatrix;
    return { kind: 'look', eye: [m[12] + 0.1 * m[0], m[13] + 0.05 * m[5], m[14] + 0.1 * m[10]], target: [m[12] + m[0], m[13] + 0.2 * m[5], m[14] + 0.3 * m[10]] };
  };
  const gltf = (req: GltfCheckRequest) => call<GltfCheckResult>((api, r: GltfCheckRequest) => api.gltfCheck(r), req);

  it('uses the stored orders (no worker build), equals the adapter on the same geometry and peel; the file without the plugin is a plain mesh', async () => {
    const views: ViewSpec[] = [{ kind: 'test', frame: 90 }, await insideTeapot()];
    const r = await gltf({ corrupt: 'none', views, size: SIZE, alpha: ALPHA });
    expect(r.glError).toBe(0);
    expect(r.notices).toEqual([]);
    expect([r.octosortMeshes, r.fromFile, r.buildsByPlugin]).toEqual([1, 1, 0]);
    expect(r.buildsByAdapter).toBe(1); // the counter counts
    // Without the plugin: three's plain mesh, its own index (3 per triangle), the material GLTFLoader made.
    expect(r.plainHasOctosort).toBe(false);
    expect(r.plainIndexCount).toBe(3 * r.plainTriangles);
    expect(r.plainMaterial).toBe('MeshBasicMaterial');
    for (let i = 0; i < views.length; i++) {
      const v = r.views[i];
      const peel = await project('peel', 'teapot', views[i]);
      const a = image(v.plugin), b = image(v.adapter), p = image(v.plain);
      const mask = coverageMask([a, b, peel], [0, 0, 0]);
      expect(v.pluginMode).toBe(i === 0 ? 'outside' : 'clipped');
      if (i === 0) expect(v.pluginCalls).toBe(1);
      expect(shareOver(a, b, mask, 0)).toBe(0);
      const vsPeel = shareOver(a, peel, mask, 1);
      const plainVsPeel = shareOver(p, peel, mask, 1);
      console.log(`three GLTF plugin view ${i}: >1/255 vs peel ${(100 * vsPeel).toFixed(3)}%, the plain mesh (three's DoubleSide) ${(100 * plainVsPeel).toFixed(3)}%`);
      expect(vsPeel).toBeLessThanOrEqual(0.001);
      expect(plainVsPeel).toBeGreaterThan(vsPeel + 0.005);
    }
    expect(session().errors).toEqual([]);
  });

  it('a corrupted octant order: a notice naming the accessor, the orders built in the worker, the same image', async () => {
    const views: ViewSpec[] = [await insideTeapot()];
    const good = await gltf({ corrupt: 'none', views, size: SIZE, alpha: ALPHA });
    const r = await gltf({ corrupt: 'octant', views, size: SIZE, alpha: ALPHA });
    console.log(`three GLTF plugin, corrupted octant order: ${r.notices[0]}`);
    expect(r.notices).toHaveLength(1);
    expect(r.notices[0]).toMatch(/accessor \d+ \(octant 1\) is not a permutation/);
    expect(r.notices[0]).toMatch(/building the orders instead/);
    expect([r.octosortMeshes, r.fromFile, r.buildsByPlugin]).toEqual([1, 0, 1]);
    expect(r.views[0].pluginMode).toBe('clipped');
    expect(r.views[0].plugin).toBe(good.views[0].plugin);
    expect(r.views[0].plugin).toBe(r.views[0].adapter);
  });

  it('a repaired bake (--orders repaired): the stored repaired orders are used (no build); one with two far ranks swapped is refused, naming the accessor', async () => {
    const { glb } = await bakeModelFile('layers.obj', layersObj(3, 0.15), { orders: 'repaired' });
    const stored = (b64: string) => call<{ notices: string[]; octosortMeshes: number; fromFile: number; builds: number }>((api, g: string) => api.gltfStoredCheck(g), b64);
    const good = await stored(Buffer.from(glb).toString('base64'));
    expect(good.notices).toEqual([]);
    expect([good.octosortMeshes, good.fromFile, good.builds]).toEqual([1, 1, 0]);
    const copy = splitGlb(glb);
    const v = accessorValues(copy.json, copy.bin, orderAccessor(copy.json, 'octants', 3));
    const first = v[0];
    v[0] = v[v.length - 1];
    v[v.length - 1] = first;
    const bad = await stored(Buffer.from(joinGlb(copy.json, copy.bin)).toString('base64'));
    expect(bad.notices).toHaveLength(1);
    expect(bad.notices[0]).toMatch(/accessor \d+ \(octant 3\) is not a repaired order/);
    expect([bad.octosortMeshes, bad.fromFile, bad.builds]).toEqual([1, 0, 1]);
  });

  it('a corrupted outside order: a notice, the octant orders still from the file (no build), the same image', async () => {
    const views: ViewSpec[] = [{ kind: 'test', frame: 90 }];
    const r = await gltf({ corrupt: 'outside', views, size: SIZE, alpha: ALPHA });
    expect(r.notices).toHaveLength(1);
    expect(r.notices[0]).toMatch(/outside orders not used.*accessor \d+ \(outside 2\)/);
    expect([r.octosortMeshes, r.fromFile, r.buildsByPlugin]).toEqual([1, 1, 0]);
    // No outside orders: a camera outside the box draws clipped octant passes, still exact.
    expect(r.views[0].pluginMode).not.toBe('outside');
    const a = image(r.views[0].plugin), b = image(r.views[0].adapter);
    expect(shareOver(a, b, coverageMask([a, b], [0, 0, 0]), 1)).toBe(0);
  });

  it('a meshopt-compressed bake (GLTFLoader decodes it): the stored orders, the same image', async () => {
    const views: ViewSpec[] = [await insideTeapot()];
    const r = await gltf({ corrupt: 'none', compress: 'meshopt', views, size: SIZE, alpha: ALPHA });
    expect(r.notices).toEqual([]);
    expect([r.octosortMeshes, r.fromFile, r.buildsByPlugin]).toEqual([1, 1, 0]);
    expect(r.views[0].plugin).toBe(r.views[0].adapter);
  });
});
