// The glTF node tree of the scene we draw, flattened to (mesh, world matrix) instances.
//
// Read here, from the checked JSON, rather than through gltf-transform's Node graph, because
// the node tree is where a small file can do the most harm: a child listed under two parents
// (or twice under one) doubles the instances at every level, so 30 nodes can ask for 2^30
// copies of a mesh, and a cycle never ends. The glTF spec forbids both (nodes form disjoint
// strict trees; a scene's nodes are roots), and once both are refused every node is visited at
// most once, so the instance count is bounded by the node count.
//
// Matrices are column-major 4x4 in float64 (glTF's layout); composing TRS ourselves also keeps
// a node `matrix` with shear exactly as written, where decomposing it into TRS would not.
import {
  FieldError,
  finiteNumbers,
  has,
  index,
  optionalArray,
  optionalIndex,
  optionalObjects,
  own,
  quote,
  type JsonObject,
} from './json-fields';

export type Matrix4 = Float64Array;

export interface Instance {
  /** Index into the file's `meshes`. */
  readonly mesh: number;
  /** World matrix, column-major. */
  readonly matrix: Matrix4;
  /** For messages: "node 'name'" (quoted short), or "nodes[3]" when it has no name. */
  readonly node: string;
}

export interface SceneRead {
  readonly instances: Instance[];
  /** Nodes of the drawn scene that have a skin (drawn in their bind pose). */
  readonly skinned: number;
}

const IDENTITY = (): Matrix4 => new Float64Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);

/**
 * The instances of the default scene (`scene`, else `scenes[0]`); without scenes, every mesh
 * once, untransformed (a file may be a mesh library that instantiates nothing).
 */
export function readScene(json: JsonObject, meshCount: number): SceneRead {
  const nodes = optionalObjects(json, 'nodes', 'nodes');
  const scenes = optionalObjects(json, 'scenes', 'scenes');
  const sceneIndex = optionalIndex(own(json, 'scene'), 'scene', scenes.length, 'scenes') ?? (scenes.length > 0 ? 0 : undefined);
  if (sceneIndex === undefined) {
    return { instances: Array.from({ length: meshCount }, (_, mesh) => ({ mesh, matrix: IDENTITY(), node: 'no node (the file has no scene)' })), skinned: 0 };
  }

  const children = nodes.map((node, i) =>
    optionalArray(node, 'children', `nodes[${i}].children`).map((c, k) => index(c, `nodes[${i}].children[${k}]`, nodes.length, 'nodes')),
  );
  const parentOf = new Int32Array(nodes.length).fill(-1);
  children.forEach((list, i) => list.forEach((c, k) => {
    const path = `nodes[${i}].children[${k}]`;
    if (c === i) throw new FieldError(path, `is ${c}: a node cannot be its own child`);
    if (parentOf[c] >= 0) throw new FieldError(path, `is ${c}, already a child of nodes[${parentOf[c]}] (nodes must form trees)`);
    parentOf[c] = i;
  }));

  const scenePath = `scenes[${sceneIndex}].nodes`;
  const roots = optionalArray(scenes[sceneIndex], 'nodes', scenePath).map((r, k) => index(r, `${scenePath}[${k}]`, nodes.length, 'nodes'));
  const listed = new Set<number>();
  roots.forEach((r, k) => {
    if (parentOf[r] >= 0) throw new FieldError(`${scenePath}[${k}]`, `is ${r}, a child of nodes[${parentOf[r]}]; a scene lists root nodes only`);
    if (listed.has(r)) throw new FieldError(`${scenePath}[${k}]`, `is ${r}, listed twice`);
    listed.add(r);
  });

  const instances: Instance[] = [];
  let skinned = 0;
  // Iterative, so a 100,000-deep chain of nodes cannot overflow the call stack.
  const stack: { node: number; parent: Matrix4 }[] = roots.map((node) => ({ node, parent: IDENTITY() })).reverse();
  while (stack.length > 0) {
    const { node, parent } = stack.pop()!;
    const def = nodes[node];
    const world = multiply(parent, localMatrix(def, `nodes[${node}]`));
    const mesh = optionalIndex(own(def, 'mesh'), `nodes[${node}].mesh`, meshCount, 'meshes');
    if (mesh !== undefined) {
      const name = own(def, 'name');
      instances.push({ mesh, matrix: world, node: typeof name === 'string' && name !== '' ? `node ${quote(name)}` : `nodes[${node}]` });
      if (has(def, 'skin')) skinned++;
    }
    for (let k = children[node].length - 1; k >= 0; k--) stack.push({ node: children[node][k], parent: world });
  }
  return { instances, skinned };
}

/** `matrix` when given (the spec forbids it beside TRS), else translation * rotation * scale. */
function localMatrix(node: JsonObject, path: string): Matrix4 {
  if (own(node, 'matrix') !== undefined) return new Float64Array(finiteNumbers(own(node, 'matrix'), `${path}.matrix`, 16));
  const t = own(node, 'translation') === undefined ? [0, 0, 0] : finiteNumbers(own(node, 'translation'), `${path}.translation`, 3);
  const s = own(node, 'scale') === undefined ? [1, 1, 1] : finiteNumbers(own(node, 'scale'), `${path}.scale`, 3);
  let [x, y, z, w] = own(node, 'rotation') === undefined ? [0, 0, 0, 1] : finiteNumbers(own(node, 'rotation'), `${path}.rotation`, 4);
  // The spec asks for unit quaternions; exporters round, so normalise, but a zero one has no direction.
  const length = Math.hypot(x, y, z, w);
  if (!(length > 1e-6)) throw new FieldError(`${path}.rotation`, 'is a zero quaternion; expected a unit quaternion');
  x /= length; y /= length; z /= length; w /= length;
  // Rotation matrix of a unit quaternion, columns scaled by s, translation in the last column.
  return new Float64Array([
    (1 - 2 * (y * y + z * z)) * s[0], 2 * (x * y + z * w) * s[0], 2 * (x * z - y * w) * s[0], 0,
    2 * (x * y - z * w) * s[1], (1 - 2 * (x * x + z * z)) * s[1], 2 * (y * z + x * w) * s[1], 0,
    2 * (x * z + y * w) * s[2], 2 * (y * z - x * w) * s[2], (1 - 2 * (x * x + y * y)) * s[2], 0,
    t[0], t[1], t[2], 1,
  ]);
}

function multiply(a: Matrix4, b: Matrix4): Matrix4 {
  const out = new Float64Array(16);
  for (let col = 0; col < 4; col++) {
    for (let row = 0; row < 4; row++) {
      let sum = 0;
      for (let k = 0; k < 4; k++) sum += a[k * 4 + row] * b[col * 4 + k];
      out[col * 4 + row] = sum;
    }
  }
  return out;
}
