// The fuzz property: what loading one input may and may not do.
//
// An input passes when loadModelFile either
// - rejects it with a ModelLoadError raised by our own checks (message starting with the file
//   name, at most MAX_MESSAGE characters, its cause, if any, one of our errors or a plain Error
//   a library raised on purpose, never a TypeError, RangeError or wasm trap relabelled on the
//   way out), or
// - accepts it with finite positions (and normals), and whole indices inside the vertices;
// and in both cases it takes at most SLOW_MS. Time is measured around the load, after the
// fact: a loader that hangs for good is caught by the caller's timeout instead.
import { ModelLoadError } from '../../src/io/errors';
import { loadModelFile } from '../../src/io/load';

export const MAX_MESSAGE = 400;
export const SLOW_MS = 5000;

/** Causes that mean our checks let something through to a place that crashed. */
const CRASHES = new Set(['TypeError', 'RangeError', 'ReferenceError', 'RuntimeError', 'InternalError', 'EvalError', 'URIError']);

/** Why the input fails the property, or null when it passes. */
export async function violation(name: string, bytes: Uint8Array): Promise<string | null> {
  const started = performance.now();
  let problem: string | null;
  try {
    // Notices are no part of the property (and the baked reader warns on the console by default).
    const model = await loadModelFile(name, bytes, { onNotice: () => {} });
    problem = badMesh(model.mesh.positions, model.mesh.normals, model.mesh.indices);
  } catch (error) {
    problem = badError(name, error);
  }
  const ms = performance.now() - started;
  if (problem === null && ms > SLOW_MS) problem = `took ${Math.round(ms)} ms (limit ${SLOW_MS})`;
  return problem;
}

function badError(name: string, error: unknown): string | null {
  if (!(error instanceof ModelLoadError)) return `threw ${describeError(error)}`;
  if (!error.message.startsWith(`${name}: `)) return `ModelLoadError without the file name: ${error.message.slice(0, 200)}`;
  if (error.message.length > MAX_MESSAGE) return `message is ${error.message.length} characters: ${error.message.slice(0, 200)}...`;
  // Follow the cause chain: a crash wrapped in one or two of our errors is still a crash.
  for (let cause = error.cause, depth = 0; cause !== undefined && depth < 5; depth++) {
    if (!(cause instanceof Error)) return `cause is not an Error: ${String(cause).slice(0, 100)}`;
    if (CRASHES.has(cause.name) || cause instanceof TypeError || cause instanceof RangeError) {
      return `a ${cause.name} escaped our checks: ${error.message.slice(0, 300)}`;
    }
    cause = cause.cause;
  }
  return null;
}

function badMesh(positions: Float32Array, normals: Float32Array, indices: Uint32Array): string | null {
  if (positions.length % 3 !== 0) return `positions length ${positions.length} is not a multiple of 3`;
  for (let i = 0; i < positions.length; i++) if (!Number.isFinite(positions[i])) return `position ${i} is ${positions[i]}`;
  for (let i = 0; i < normals.length; i++) if (!Number.isFinite(normals[i])) return `normal ${i} is ${normals[i]}`;
  if (indices.length === 0 || indices.length % 3 !== 0) return `index count ${indices.length}`;
  const vertices = positions.length / 3;
  for (let i = 0; i < indices.length; i++) if (indices[i] >= vertices) return `index ${i} is ${indices[i]} of ${vertices} vertices`;
  return null;
}

function describeError(error: unknown): string {
  if (error instanceof Error) return `${error.name}: ${error.message.slice(0, 300)}`;
  return String(error).slice(0, 300);
}
