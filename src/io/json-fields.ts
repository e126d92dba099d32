// Typed reads of untrusted JSON (a glTF document), each naming the field it reads.
//
// A glTF file is JSON anyone can write, so every value we read may be of the wrong type, null,
// huge, or a key like "toString" or "__proto__" that a plain-object lookup would resolve to a
// built-in. These helpers read only own properties, compare against fixed lists (never index
// an object by a string from the file), and fail with a short message that names the field
// as the Khronos validator does: `accessors[3].count is -1; expected a whole number >= 0`.

import { quote } from './errors';

export { quote };

/** A field that is missing, of the wrong type or out of range; `path` is like `nodes[2].mesh`. */
export class FieldError extends Error {
  constructor(readonly path: string, readonly problem: string) {
    super(`${path} ${problem}`);
    this.name = 'FieldError';
  }
}

export type JsonObject = { readonly [key: string]: unknown };

/** A short, safe rendering of a value for a message: never the whole of a long string or array. */
export function describe(value: unknown): string {
  if (value === null) return 'null';
  if (value === undefined) return 'missing';
  if (typeof value === 'string') return `the string ${quote(value)}`;
  if (typeof value === 'number') return String(value);
  if (typeof value === 'boolean') return String(value);
  if (Array.isArray(value)) return `an array of ${value.length}`;
  return 'an object';
}

export function isObject(value: unknown): value is JsonObject {
  return typeof value === 'object' && value !== null && !Array.isArray(value);
}

/** The own property `key` of `obj` (undefined when absent: inherited keys never count). */
export function own(obj: JsonObject, key: string): unknown {
  return Object.hasOwn(obj, key) ? obj[key] : undefined;
}

export function has(obj: JsonObject, key: string): boolean {
  return Object.hasOwn(obj, key);
}

export function expectObject(value: unknown, path: string): JsonObject {
  if (!isObject(value)) throw new FieldError(path, `is ${describe(value)}; expected an object`);
  return value;
}

/** An optional array field: [] when absent, an error when present but not an array. */
export function optionalArray(obj: JsonObject, key: string, path: string): readonly unknown[] {
  const value = own(obj, key);
  if (value === undefined) return [];
  if (!Array.isArray(value)) throw new FieldError(path, `is ${describe(value)}; expected an array`);
  return value;
}

/** An optional array of objects: each entry must be an object (null entries are an error). */
export function optionalObjects(obj: JsonObject, key: string, path: string): JsonObject[] {
  return optionalArray(obj, key, path).map((entry, i) => expectObject(entry, `${path}[${i}]`));
}

export function isCount(value: unknown): value is number {
  return typeof value === 'number' && Number.isSafeInteger(value) && value >= 0;
}

/** A whole number >= min (a count, an offset, a length). */
export function count(value: unknown, path: string, min = 0): number {
  if (!isCount(value) || value < min) throw new FieldError(path, `is ${describe(value)}; expected a whole number >= ${min}`);
  return value;
}

export function optionalCount(value: unknown, path: string, fallback: number, min = 0): number {
  return value === undefined ? fallback : count(value, path, min);
}

/** An index into a list of `length` entries called `target` (e.g. 'accessors'). */
export function index(value: unknown, path: string, length: number, target: string): number {
  if (!isCount(value)) throw new FieldError(path, `is ${describe(value)}; expected an index into ${target}`);
  if (value >= length) throw new FieldError(path, `is ${value} but ${target} has ${length} entr${length === 1 ? 'y' : 'ies'}`);
  return value;
}

export function optionalIndex(value: unknown, path: string, length: number, target: string): number | undefined {
  return value === undefined ? undefined : index(value, path, length, target);
}

/** One of a fixed list of values (compared with ===, so 'toString' never matches a number). */
export function oneOf<T extends string | number>(value: unknown, path: string, allowed: readonly T[]): T {
  const found = allowed.find((a) => a === value);
  if (found === undefined) throw new FieldError(path, `is ${describe(value)}; expected one of ${allowed.join(', ')}`);
  return found;
}

export function optionalBoolean(value: unknown, path: string): boolean {
  if (value === undefined) return false;
  if (typeof value !== 'boolean') throw new FieldError(path, `is ${describe(value)}; expected true or false`);
  return value;
}

export function optionalString(value: unknown, path: string): string | undefined {
  if (value === undefined) return undefined;
  if (typeof value !== 'string') throw new FieldError(path, `is ${describe(value)}; expected a string`);
  return value;
}

/** Exactly `n` finite numbers (a translation, a quaternion, a matrix). */
export function finiteNumbers(value: unknown, path: string, n: number): number[] {
  if (!Array.isArray(value) || value.length !== n || !value.every((x) => typeof x === 'number' && Number.isFinite(x))) {
    throw new FieldError(path, `is ${describe(value)}; expected an array of ${n} finite numbers`);
  }
  return value as number[];
}
