// One minimised file per finding of the hostile-input review (issue 16), kept in
// test/fixtures/gltf/. Each either fails with a ModelLoadError raised by our own checks whose
// message names the field and stays short, or, where only parts we do not draw are broken,
// loads its one triangle with a notice.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { ModelLoadError } from '../../src/io/errors';
import { FieldError } from '../../src/io/json-fields';
import { loadModelFile } from '../../src/io/load';
import { dracoSeed, glbBytes } from '../fuzz/seeds';
import { expectLoadError } from './helpers';

const fixture = (name: string): Uint8Array => readFileSync(new URL(`../fixtures/gltf/${name}`, import.meta.url));
const MAX_MESSAGE = 300;

/** [file, the field the message must name, the whole message after "<file>: "]. */
const REFUSED: [string, string, string][] = [
  ['huge-accessor.gltf', 'accessors[0].count', 'accessors[0].count is 1073741824 with no bufferView: 12 GiB of zeros, more than the whole file (343 bytes)'],
  ['buffers-not-array.gltf', 'buffers', 'buffers is an object; expected an array'],
  ['buffer-null.gltf', 'buffers[0]', 'buffers[0] is null; expected an object'],
  ['bufferviews-not-array.gltf', 'bufferViews', "bufferViews is the string 'none'; expected an array"],
  ['accessors-not-array.gltf', 'accessors', 'accessors is 3; expected an array'],
  ['accessor-null.gltf', 'accessors[0]', 'accessors[0] is null; expected an object'],
  ['extensionsused-not-array.gltf', 'extensionsUsed', "extensionsUsed is the string 'KHR_mesh_quantization'; expected an array"],
  ['extensionsrequired-not-array.gltf', 'extensionsRequired', 'extensionsRequired is an object; expected an array'],
  ['uri-not-string.gltf', 'buffers[0].uri', 'buffers[0].uri is 17; expected a string'],
  ['long-buffer-uri.gltf', 'buffers[0].uri', "buffers[0].uri refers to the external file 'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...' (20004 characters); use a .glb or a .gltf with embedded data: URIs"],
  ['negative-bytestride.gltf', 'bufferViews[0].byteStride', 'bufferViews[0].byteStride is -12; expected a whole number >= 4'],
  ['componenttype-tostring.gltf', 'accessors[0].componentType', "accessors[0].componentType is the string 'toString'; expected one of 5120, 5121, 5122, 5123, 5125, 5126"],
  ['type-proto.gltf', 'accessors[0].type', "accessors[0].type is the string '__proto__'; expected one of SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3, MAT4"],
  ['dangling-scene.gltf', 'scene', 'scene is 5 but scenes has 1 entry'],
  ['dangling-node.gltf', 'scenes[0].nodes[0]', 'scenes[0].nodes[0] is 7 but nodes has 1 entry'],
  ['dangling-child.gltf', 'nodes[0].children[0]', 'nodes[0].children[0] is 9 but nodes has 1 entry'],
  ['dangling-mesh.gltf', 'nodes[0].mesh', 'nodes[0].mesh is 3 but meshes has 1 entry'],
  ['child-cycle.gltf', 'scenes[0].nodes[0]', 'scenes[0].nodes[0] is 0, a child of nodes[1]; a scene lists root nodes only'],
  ['shared-child.gltf', 'nodes[2].children[0]', 'nodes[2].children[0] is 0, already a child of nodes[1] (nodes must form trees)'],
  ['translation-null.gltf', 'nodes[0].translation', 'nodes[0].translation is null; expected an array of 3 finite numbers'],
  ['rotation-false.gltf', 'nodes[0].rotation', 'nodes[0].rotation is false; expected an array of 4 finite numbers'],
  ['matrix-short.gltf', 'nodes[0].matrix', 'nodes[0].matrix is an array of 12; expected an array of 16 finite numbers'],
  ['draco-missing-fields.gltf', 'meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.bufferView',
    'meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.bufferView is missing; expected an index into bufferViews'],
  ['draco-dangling-bufferview.gltf', 'meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.bufferView',
    'meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.bufferView is 4 but bufferViews has 1 entry'],
  ['draco-no-position.gltf', 'meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.attributes.POSITION',
    'meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.attributes.POSITION is missing; expected a whole number >= 0'],
  ['sparse-index-out-of-range.gltf', 'accessors[0].sparse.indices', "accessors[0].sparse.indices entry 0 is 7, outside the accessor's 3 elements"],
];

/** [file, the notices it must give]: broken only in what we do not draw, so the triangle loads. */
const LOADED: [string, string[]][] = [
  ['triangle.gltf', []],
  // EXT_meshopt_compression is supported since the baked format (issue 13); none of its views is compressed.
  ['required-meshopt.gltf', []],
  ['images-not-array.gltf', []],
  ['image-bufferview-null.gltf', []],
  ['proto-image-uri.gltf', []],
  ['dangling-texture-refs.gltf', []],
  ['dangling-skin.gltf', ['1 skinned mesh instance(s) drawn in their bind pose (skins are not applied)']],
  ['camera-types.gltf', ['3 cameras ignored (the mesh is drawn at rest)']],
  ['malformed-animations.gltf', ['2 animations ignored (the mesh is drawn at rest)']],
];

describe('glTF regressions from hostile files', () => {
  it.each(REFUSED)('%s is refused, naming %s', async (name, field, detail) => {
    let caught: unknown;
    try {
      await loadModelFile(name, fixture(name));
    } catch (e) {
      caught = e;
    }
    expect(caught).toBeInstanceOf(ModelLoadError);
    const error = caught as ModelLoadError;
    // Raised by our shape check, not a library exception relabelled on the way out.
    expect(error.cause).toBeInstanceOf(FieldError);
    expect((error.cause as FieldError).path).toBe(field);
    expect(error.message).toBe(`${name}: ${detail}`);
    expect(error.message.length).toBeLessThanOrEqual(MAX_MESSAGE);
  });

  it.each(LOADED)('%s loads its triangle', async (name, expected) => {
    const notices: string[] = [];
    const model = await loadModelFile(name, fixture(name), { onNotice: (n) => notices.push(n) });
    expect(model.mesh.indices.length).toBe(3);
    expect(notices).toEqual(expected.map((n) => `${name}: ${n}`));
  });
});

/** The parts of Suzanne's JSON the Draco cases edit. */
interface SuzanneJson {
  accessors: { count: number }[];
  bufferViews: { byteLength: number }[];
  meshes: { primitives: { extensions: { KHR_draco_mesh_compression: { attributes: Record<string, number> } } }[] }[];
}

describe('Draco fields that disagree with the stream', () => {
  /** Suzanne (a Draco GLB: POSITION is accessor 1, NORMAL accessor 2) with its JSON edited. */
  async function suzanneWith(edit: (json: SuzanneJson) => void): Promise<Uint8Array> {
    const seed = await dracoSeed();
    const json = structuredClone(seed.json) as SuzanneJson;
    edit(json);
    return glbBytes(json, seed.bin!);
  }

  it.each<[string, (json: SuzanneJson) => void, string]>([
    ['an attribute id the stream lacks', (j) => { j.meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.attributes.NORMAL = 7; },
      'accessors[2].count is 7872 but its Draco attribute is not in the stream'],
    ['a count the stream does not decode to', (j) => { j.accessors[1].count = 100; },
      'accessors[1].count is 100 but its Draco data decodes to 7872'],
    // The decoder's own refusal, passed on with the stage named.
    ['a stream cut short', (j) => { j.bufferViews[0].byteLength = 100; }, 'glTF: [KHR_draco_mesh_compression] Decoding failure.'],
  ])('%s is refused', async (_, edit, detail) => {
    await expectLoadError(loadModelFile('s.glb', await suzanneWith(edit)), `s.glb: ${detail}`);
  });
});
