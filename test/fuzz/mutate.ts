// Mutations of a seed file as fast-check arbitraries: each is a small description (which byte,
// which number, which JSON field, what value) applied to the seed, so fast-check can shrink a
// failing input to the fewest, smallest edits that still fail.
import fc from 'fast-check';
import { glbBytes, gltfText, type Seed } from './seeds';

/** Numbers that sit on the edges the loaders must handle: signs, 2^n boundaries, overflow. */
const EDGE_INTEGERS = [0, 1, 2, 3, 4, -1, -2, 255, 256, 65535, 65536, 2 ** 24, 2 ** 30, 2 ** 31 - 1, 2 ** 31, 2 ** 32 - 1, 2 ** 32, 2 ** 53];

const edgeU32 = fc.oneof(
  fc.constantFrom(...EDGE_INTEGERS.map((n) => n >>> 0)),
  fc.integer({ min: 0, max: 0xffffffff }),
);

const numeral = fc.oneof(
  fc.constantFrom(
    '0', '-0', '1', '-1', '3', '1.5', '-2.5e3', '4294967295', '4294967296', '2147483648', '9007199254740993',
    '1e308', '-1e308', '1e309', '1e-400', 'nan', 'NaN', 'inf', '-inf', 'Infinity', '0x10', '1_0', '+', '-', '.', 'e5', '',
    '9'.repeat(400),
  ),
  fc.integer({ min: -10, max: 100 }).map(String),
  fc.double({ noNaN: false }).map(String),
);

/** Values a hostile glTF would put in a field: wrong types, built-in keys, edge numbers. */
const jsonValue: fc.Arbitrary<unknown> = fc.oneof(
  { weight: 4, arbitrary: fc.constantFrom<unknown>(
    null, true, false, 0, 1, 2, 3, 5, -1, -4, 1.5, 2 ** 30, 2 ** 31, 2 ** 32, 2 ** 53, 1e308, -1e308,
    'toString', '__proto__', 'constructor', 'hasOwnProperty', '', 'data:,', 'data:;base64,@@', 'x.bin',
    'SCALAR', 'VEC3', 'MAT4', 5120, 5121, 5123, 5125, 5126, 5130, [], [null], [0], [0, 0, 0], [1, 2, 3, 4], {}, JSON.parse('{"__proto__": {"count": 1}}') as unknown,
  ) },
  { weight: 2, arbitrary: fc.integer({ min: -8, max: 300 }) },
  { weight: 1, arbitrary: fc.jsonValue({ maxDepth: 2 }) },
);

export type Edit =
  | { kind: 'set'; at: number; value: number }
  | { kind: 'insert'; at: number; bytes: Uint8Array }
  | { kind: 'delete'; at: number; length: number }
  | { kind: 'truncate'; at: number }
  | { kind: 'duplicate'; at: number; length: number }
  | { kind: 'u32'; at: number; value: number; little: boolean }
  | { kind: 'count'; site: number; value: number }
  | { kind: 'number'; occurrence: number; text: string }
  | { kind: 'json'; path: number; op: 'set' | 'delete' | 'copy' | 'add'; value: unknown; from: number; key: string };

const position = fc.nat({ max: 1 << 20 });

const byteEdit: fc.Arbitrary<Edit> = fc.oneof(
  fc.record({ kind: fc.constant('set' as const), at: position, value: fc.integer({ min: 0, max: 255 }) }),
  fc.record({ kind: fc.constant('insert' as const), at: position, bytes: fc.uint8Array({ minLength: 1, maxLength: 16 }) }),
  fc.record({ kind: fc.constant('delete' as const), at: position, length: fc.integer({ min: 1, max: 64 }) }),
  fc.record({ kind: fc.constant('truncate' as const), at: position }),
  fc.record({ kind: fc.constant('duplicate' as const), at: position, length: fc.integer({ min: 1, max: 64 }) }),
  fc.record({ kind: fc.constant('u32' as const), at: position, value: edgeU32, little: fc.boolean() }),
);

const countEdit: fc.Arbitrary<Edit> = fc.record({ kind: fc.constant('count' as const), site: fc.nat(), value: edgeU32 });
const numberEdit: fc.Arbitrary<Edit> = fc.record({ kind: fc.constant('number' as const), occurrence: fc.nat(), text: numeral });
const jsonEdit: fc.Arbitrary<Edit> = fc.record({
  kind: fc.constant('json' as const),
  path: fc.nat(),
  op: fc.constantFrom('set' as const, 'set' as const, 'set' as const, 'delete' as const, 'copy' as const, 'add' as const),
  value: jsonValue,
  from: fc.nat(),
  key: fc.constantFrom(
    'bufferView', 'byteOffset', 'byteStride', 'byteLength', 'buffer', 'uri', 'count', 'componentType', 'type', 'normalized',
    'sparse', 'indices', 'values', 'mode', 'attributes', 'POSITION', 'NORMAL', 'targets', 'extensions', 'KHR_draco_mesh_compression',
    'children', 'mesh', 'matrix', 'translation', 'rotation', 'scale', 'skin', 'camera', 'scene', 'nodes', 'primitives', '__proto__',
  ),
});

/** The edits that make sense for a seed: JSON fields for glTF, numbers for text, counts for binary. */
export function editsFor(seed: Seed): fc.Arbitrary<Edit[]> {
  const kinds: fc.Arbitrary<Edit>[] = [byteEdit];
  if (seed.kind === 'text' || seed.name.endsWith('.ply')) kinds.push(numberEdit, numberEdit);
  if (seed.countOffsets) kinds.push(countEdit);
  if (seed.json !== undefined) kinds.push(jsonEdit, jsonEdit, jsonEdit);
  return fc.array(fc.oneof(...kinds), { minLength: 1, maxLength: 6 });
}

/** The seed with the edits applied: JSON edits first (on the document), then bytes. */
export function applyEdits(seed: Seed, edits: readonly Edit[]): Uint8Array {
  let bytes = seed.bytes;
  const jsonEdits = edits.filter((e) => e.kind === 'json');
  if (jsonEdits.length > 0 && seed.json !== undefined && seed.bin) {
    const doc = structuredClone(seed.json);
    const root = { doc };
    for (const edit of jsonEdits) applyJson(root, edit);
    bytes = seed.kind === 'glb' ? glbBytes(root.doc, seed.bin) : gltfText(root.doc, seed.bin);
  }
  for (const edit of edits) if (edit.kind !== 'json') bytes = applyBytes(seed, bytes, edit);
  return bytes;
}

function applyBytes(seed: Seed, input: Uint8Array, edit: Edit): Uint8Array {
  const n = input.length;
  const at = n === 0 ? 0 : ('at' in edit ? edit.at % n : 0);
  switch (edit.kind) {
    case 'set': {
      if (n === 0) return input;
      const out = input.slice();
      out[at] = edit.value;
      return out;
    }
    case 'insert': return concat(input.subarray(0, at), edit.bytes, input.subarray(at));
    case 'delete': return concat(input.subarray(0, at), input.subarray(Math.min(n, at + edit.length)));
    case 'truncate': return input.slice(0, at);
    case 'duplicate': return concat(input.subarray(0, at), input.subarray(at, at + edit.length), input.subarray(at));
    case 'u32': {
      if (n < 4) return input;
      const out = input.slice();
      new DataView(out.buffer).setUint32(Math.min(at, n - 4), edit.value, edit.little);
      return out;
    }
    case 'count': {
      const sites = seed.countOffsets ?? [];
      const site = sites[edit.site % Math.max(1, sites.length)];
      if (site === undefined || site + 4 > n) return input;
      const out = input.slice();
      new DataView(out.buffer).setUint32(site, edit.value, true);
      return out;
    }
    case 'number': return replaceNumber(input, edit.occurrence, edit.text);
    case 'json': return input;
  }
}

const NUMBER = /[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?/g;

/** Replaces the `occurrence`-th numeral of the text (cyclically) by `text`; a binary tail is kept. */
function replaceNumber(input: Uint8Array, occurrence: number, text: string): Uint8Array {
  // Latin-1 keeps one character per byte, so a binary PLY body survives the round trip.
  let s = '';
  for (let i = 0; i < input.length; i++) s += String.fromCharCode(input[i]);
  const headerEnd = s.indexOf('end_header');
  const searchable = headerEnd >= 0 && !s.startsWith('ply\nformat ascii') ? s.slice(0, headerEnd) : s;
  const matches = [...searchable.matchAll(NUMBER)];
  if (matches.length === 0) return input;
  const m = matches[occurrence % matches.length];
  const out = s.slice(0, m.index) + text + s.slice(m.index + m[0].length);
  const bytes = new Uint8Array(out.length);
  for (let i = 0; i < out.length; i++) bytes[i] = out.charCodeAt(i) & 0xff;
  return bytes;
}

type Container = Record<string, unknown> | unknown[];

/** Every (container, key) in the document, in a fixed depth-first order. */
function slots(root: { doc: unknown }): [Container, string | number][] {
  const out: [Container, string | number][] = [[root as Container, 'doc']];
  const walk = (value: unknown) => {
    if (Array.isArray(value)) value.forEach((v, i) => { out.push([value, i]); walk(v); });
    else if (typeof value === 'object' && value !== null) {
      for (const key of Object.keys(value)) { out.push([value as Container, key]); walk((value as Record<string, unknown>)[key]); }
    }
  };
  walk(root.doc);
  return out;
}

function applyJson(root: { doc: unknown }, edit: Extract<Edit, { kind: 'json' }>): void {
  const all = slots(root);
  // Never delete the root itself; everything else is fair game.
  const [container, key] = all[edit.op === 'delete' ? 1 + (edit.path % Math.max(1, all.length - 1)) : edit.path % all.length] ?? all[0];
  const get = (c: Container, k: string | number) => (c as Record<string | number, unknown>)[k];
  if (edit.op === 'delete' && container !== (root as Container)) {
    if (Array.isArray(container)) container.splice(key as number, 1);
    else delete (container as Record<string, unknown>)[key as string];
    return;
  }
  if (edit.op === 'add') {
    // A field the seed lacks, on some object of the document (e.g. a sparse block on an accessor).
    const objects = all.map(([c, k]) => get(c, k)).filter((v): v is Record<string, unknown> => typeof v === 'object' && v !== null && !Array.isArray(v));
    if (objects.length === 0) return;
    const target = objects[edit.path % objects.length];
    // defineProperty, so '__proto__' becomes an own key as JSON.parse would make it.
    Object.defineProperty(target, edit.key, { value: structuredClone(edit.value), enumerable: true, writable: true, configurable: true });
    return;
  }
  // 'copy' moves another field's value here: a real index, name or array in the wrong place
  // finds more than random values do.
  const value = edit.op === 'copy' ? structuredClone(get(...all[edit.from % all.length])) : structuredClone(edit.value);
  (container as Record<string | number, unknown>)[key] = value;
}

function concat(...parts: Uint8Array[]): Uint8Array {
  const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let o = 0;
  for (const p of parts) { out.set(p, o); o += p.length; }
  return out;
}
