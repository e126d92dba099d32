// The glTF reader's shape check (src/io/gltf-shape.ts) over what the baked format adds: the
// EXT_meshopt_compression views and fallback buffers, and the OCTOSORT_fixed_orders order
// accessors. A bad geometry field is refused naming it (a FieldError, before gltf-transform
// or the meshopt decoder sees it, and before any allocation it asks for); a bad order
// accessor only costs the stored orders (a notice; the loader builds them).
import { beforeAll, describe, expect, it } from 'vitest';
import { bakeModelFile } from '../../src/io/baked/write';
import { ModelLoadError } from '../../src/io/errors';
import { FieldError } from '../../src/io/json-fields';
import { loadModelFile } from '../../src/io/load';
import { crossingGridsObj, joinGlb, orderAccessor, splitGlb, type GltfJson } from './baked-helpers';

const MESHOPT = 'EXT_meshopt_compression';
interface MeshoptView { buffer: number; byteOffset?: number; byteLength: number; byteStride: number; count: number; mode: string }
type View = GltfJson['bufferViews'][number] & { byteStride?: number; extensions?: { [MESHOPT]?: MeshoptView } };
type Buffer = { byteLength: number; uri?: string; extensions?: { [MESHOPT]?: { fallback?: boolean } } };

async function refusal(glb: Uint8Array): Promise<ModelLoadError> {
  const error = await loadModelFile('m.glb', glb, { onNotice: () => {} }).then(() => null, (e: unknown) => e);
  expect(error).toBeInstanceOf(ModelLoadError);
  expect((error as ModelLoadError).cause, (error as Error).message).toBeInstanceOf(FieldError);
  return error as ModelLoadError;
}

describe('EXT_meshopt_compression views are checked before decoding', () => {
  let meshopt: Uint8Array;
  beforeAll(async () => { meshopt = (await bakeModelFile('grids.obj', crossingGridsObj(), { compress: 'meshopt' })).glb; });

  /** The meshopt bake with its JSON edited; `v` is a compressed view (the first), `views` all of them. */
  const edited = (edit: (json: GltfJson, v: View, views: View[]) => void): Uint8Array => {
    const { json, bin } = splitGlb(meshopt);
    const views = json.bufferViews as View[];
    edit(json, views.find((x) => x.extensions?.[MESHOPT])!, views);
    return joinGlb(json, bin);
  };

  it('the unedited file loads with its orders', async () => {
    const model = await loadModelFile('m.glb', meshopt, { onNotice: (n) => { throw new Error(n); } });
    expect(model.fixedOrders).toBeDefined();
    expect(model.outsideOrders).toBeDefined();
  });

  it('a decoded size far beyond what the compressed bytes can hold (no allocation of it)', async () => {
    const error = await refusal(edited((json, v) => {
      const m = v.extensions![MESHOPT]!;
      m.count = Math.floor(2 ** 31 / m.byteStride);
      v.byteLength = m.count * m.byteStride;
      (json.buffers as Buffer[])[v.buffer].byteLength = 2 ** 32;
      m.byteLength = 64;
    }));
    expect(error.message).toMatch(/bufferViews\[\d+\]\.extensions\.EXT_meshopt_compression\.byteLength is 64, too few bytes to decode to 2 GiB/);
  });

  it('a compressed range past the end of its buffer', async () => {
    const error = await refusal(edited((json, v) => { v.extensions![MESHOPT]!.byteOffset = (json.buffers as Buffer[])[0].byteLength; }));
    expect(error.message).toMatch(/EXT_meshopt_compression\.byteLength is \d+: from byteOffset \d+ it ends at byte \d+, but buffers\[0\] holds \d+/);
  });

  it('count x byteStride that is not the view', async () => {
    const error = await refusal(edited((_, v) => { v.extensions![MESHOPT]!.count += 1; }));
    expect(error.message).toMatch(/EXT_meshopt_compression\.count is \d+: \d+ x byteStride \d+ is not the view's byteLength \d+/);
  });

  it('an unknown mode', async () => {
    const error = await refusal(edited((_, v) => { v.extensions![MESHOPT]!.mode = 'toString'; }));
    expect(error.message).toMatch(/EXT_meshopt_compression\.mode is the string 'toString'; expected one of ATTRIBUTES, TRIANGLES, INDICES/);
  });

  it('a plain view on the fallback buffer, which holds no bytes', async () => {
    const error = await refusal(edited((_, v, views) => {
      for (const x of views) if (x.buffer === v.buffer) delete x.extensions;
    }));
    expect(error.message).toMatch(/bufferViews\[\d+\]\.buffer is \d+, an EXT_meshopt_compression fallback buffer with no bytes, but the view is not compressed/);
  });
});

describe('OCTOSORT_fixed_orders order accessors are checked like any accessor', () => {
  let plain: Uint8Array;
  beforeAll(async () => { plain = (await bakeModelFile('grids.obj', crossingGridsObj())).glb; });

  async function loadEdited(edit: (json: GltfJson) => void) {
    const { json, bin } = splitGlb(plain);
    edit(json);
    const notices: string[] = [];
    const model = await loadModelFile('g.glb', joinGlb(json, bin), { onNotice: (n) => notices.push(n) });
    return { model, notices };
  }

  it('an octant order reading past its bufferView: stored orders dropped, the mesh loads', async () => {
    const { model, notices } = await loadEdited((json) => { json.accessors[orderAccessor(json, 'octants', 1)].byteOffset = 1 << 20; });
    expect(notices).toHaveLength(1);
    expect(notices[0]).toMatch(/^g\.glb: OCTOSORT_fixed_orders of mesh 'grids' primitive 0 not used: accessors\[\d+\]\.count is \d+: read from byteOffset 1048576 it runs \d+ bytes past the end of bufferViews\[\d+\]/);
    expect(model.fixedOrders).toBeUndefined();
    expect(model.mesh.indices.length).toBeGreaterThan(0);
  });

  it('a bad outside list costs the outside orders only', async () => {
    const { model, notices } = await loadEdited((json) => { json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders.outside = 'all' as never; });
    expect(notices).toEqual(["g.glb: OCTOSORT_fixed_orders outside orders of mesh 'grids' primitive 0 not used: meshes[0].primitives[0].extensions.OCTOSORT_fixed_orders.outside is the string 'all'; expected an array of accessor indices; the octant orders are"]);
    expect(model.fixedOrders).toBeDefined();
    expect(model.outsideOrders).toBeUndefined();
  });

  it('more order lists than the format has', async () => {
    const { model, notices } = await loadEdited((json) => {
      const ext = json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders;
      ext.octants = Array.from({ length: 1000 }, () => ext.octants[0]);
    });
    expect(notices[0]).toMatch(/OCTOSORT_fixed_orders\.octants has 1000 entries; at most 18/);
    expect(model.fixedOrders).toBeUndefined();
  });
});
