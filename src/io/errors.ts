import { MeshError } from '../core/mesh';

/**
 * Every failure to turn a file into a model: malformed, truncated, too large, unknown format,
 * or rejected by `prepareModel`. The message always starts with the file name, so a user who
 * dropped five files on the page knows which one is broken; `detail` is the same text without
 * the name, `cause` keeps the library exception or `MeshError` it replaces.
 */
export class ModelLoadError extends Error {
  constructor(readonly file: string, readonly detail: string, options?: { cause?: unknown }) {
    super(`${file}: ${detail}`, options);
    this.name = 'ModelLoadError';
  }
}

/**
 * Turns anything thrown while reading `file` into a `ModelLoadError`. A `MeshError` keeps its
 * text (minus its own `where:` prefix, which would repeat the model name); library exceptions
 * (gltf-transform, the Draco decoder, JSON.parse, typed-array RangeErrors) are prefixed by
 * `context` so the message says which stage failed.
 */
export function asLoadError(file: string, error: unknown, context?: string): ModelLoadError {
  if (error instanceof ModelLoadError) return error;
  if (error instanceof MeshError) {
    const prefix = `${error.where}: `;
    const text = error.message.startsWith(prefix) ? error.message.slice(prefix.length) : error.message;
    return new ModelLoadError(file, text, { cause: error });
  }
  const text = error instanceof Error ? error.message : String(error);
  return new ModelLoadError(file, context ? `${context}: ${text}` : text, { cause: error });
}

/** Text from a file is quoted at most this long, so a message stays a few hundred characters. */
const QUOTE_CHARS = 40;

/**
 * `'abc'`, or the first QUOTE_CHARS characters and the length of a longer string: a file can
 * hold a million-character token, and a message that repeats it helps nobody.
 */
export function quote(text: string, max = QUOTE_CHARS): string {
  return text.length <= max ? `'${text}'` : `'${text.slice(0, max)}...' (${text.length} characters)`;
}

/** Names for a message: the first few, quoted, then how many there are in all. */
export function quoteList(names: readonly string[], max = 8): string {
  const shown = names.slice(0, max).map((n) => quote(n, 24)).join(', ');
  return names.length > max ? `${shown}, ... (${names.length} in all)` : shown;
}
