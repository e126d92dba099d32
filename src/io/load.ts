// One entry point from a dropped or read file to a Model: the extension picks the format,
// the bytes pick the variant (ASCII/binary STL, GLB/JSON glTF), prepareModel validates.
import { prepareModel, type Model, type RawGeometry } from '../core/mesh';
import { bakedReaderFor } from './baked/read';
import { formatBytes } from './budget';
import { asLoadError, ModelLoadError } from './errors';
import { parseGltf, type GltfReadHooks } from './gltf';
import { parseObj } from './obj';
import { parsePly } from './ply';
import type { ParseOptions } from './parse-options';
import { parseStl } from './stl';

/**
 * Files above 1 GiB are refused before parsing. The parsed mesh needs several times the
 * file's size (soups, welding tables, then the typed arrays), and a browser tab that runs
 * out of memory dies without an error we could show. A 1 GiB binary STL is ~21M triangles.
 */
export const MAX_MODEL_FILE_BYTES = 1 << 30;

export const MODEL_FILE_EXTENSIONS = ['.obj', '.stl', '.ply', '.gltf', '.glb'] as const;

type Parser = (file: string, bytes: Uint8Array, options: LoadOptions) => RawGeometry | Promise<RawGeometry>;

const PARSERS: Record<(typeof MODEL_FILE_EXTENSIONS)[number], { format: string; parse: Parser }> = {
  '.obj': { format: 'OBJ', parse: parseObj },
  '.stl': { format: 'STL', parse: parseStl },
  '.ply': { format: 'PLY', parse: parsePly },
  // .gltf and .glb share a parser: it goes by the GLB magic, so a misnamed file still loads.
  '.gltf': { format: 'glTF', parse: parseGltf },
  '.glb': { format: 'glTF', parse: parseGltf },
};

export interface LoadOptions extends ParseOptions {
  /** Refuse larger files (bytes). Default and ceiling in practice: MAX_MODEL_FILE_BYTES. */
  maxBytes?: number;
  /** What a glTF read should also read (the baked format's orders); see src/io/baked/read.ts. */
  gltf?: GltfReadHooks;
}

/** The lower-case extension of a file name or path, with its dot ('' if none). */
export function extensionOf(name: string): string {
  const base = name.slice(Math.max(name.lastIndexOf('/'), name.lastIndexOf('\\')) + 1);
  const dot = base.lastIndexOf('.');
  return dot > 0 ? base.slice(dot).toLowerCase() : '';
}

/** 'models/Bunny.ply' -> 'Bunny': the Model's name; the full name given is its source. */
export function modelNameOf(name: string): string {
  const base = name.slice(Math.max(name.lastIndexOf('/'), name.lastIndexOf('\\')) + 1);
  const dot = base.lastIndexOf('.');
  return dot > 0 ? base.slice(0, dot) : base;
}

export function isModelFileName(name: string): boolean {
  return (MODEL_FILE_EXTENSIONS as readonly string[]).includes(extensionOf(name));
}

/**
 * Reads an OBJ, STL, PLY, glTF or GLB file into a validated, normalised Model whose source is
 * `name`. Every failure is a ModelLoadError whose message starts with `name`.
 */
export async function loadModelFile(name: string, data: ArrayBuffer | ArrayBufferView, options: LoadOptions = {}): Promise<Model> {
  const bytes = ArrayBuffer.isView(data)
    ? new Uint8Array(data.buffer, data.byteOffset, data.byteLength)
    : new Uint8Array(data);
  // A baked glTF (src/io/baked) brings its orders: read them with the geometry, attach them after.
  const sniff = entryFor(name)?.format === 'glTF' && bytes.byteLength <= (options.maxBytes ?? MAX_MODEL_FILE_BYTES);
  const baked = sniff ? bakedReaderFor(bytes) : null;
  const raw = await parseModelFile(name, bytes, baked ? { ...options, gltf: baked.hooks } : options);
  let model: Model;
  try {
    model = prepareModel(modelNameOf(name), name, raw);
  } catch (error) {
    throw asLoadError(name, error);
  }
  // Why stored orders were not used matters to whoever baked the file: default console.warn.
  const notice = options.onNotice ?? console.warn;
  return baked ? baked.attach(model, (m) => notice(`${name}: ${m}`)) : model;
}

function entryFor(name: string): { format: string; parse: Parser } | undefined {
  return (PARSERS as Record<string, { format: string; parse: Parser } | undefined>)[extensionOf(name)];
}

/** The raw geometry of a model file, before prepareModel (for tools that want source units). */
export async function parseModelFile(name: string, bytes: Uint8Array, options: LoadOptions = {}): Promise<RawGeometry> {
  const maxBytes = options.maxBytes ?? MAX_MODEL_FILE_BYTES;
  const ext = extensionOf(name);
  const entry = entryFor(name);
  if (!entry) {
    const what = ext ? `unknown file extension '${ext}'` : 'no file extension';
    throw new ModelLoadError(name, `${what}; supported: ${MODEL_FILE_EXTENSIONS.join(', ')}`);
  }
  if (bytes.byteLength > maxBytes) {
    throw new ModelLoadError(name, `file is ${formatBytes(bytes.byteLength)}, over the ${formatBytes(maxBytes)} limit for model files`);
  }
  if (bytes.byteLength === 0) throw new ModelLoadError(name, 'file is empty');
  try {
    return await entry.parse(name, bytes, options);
  } catch (error) {
    // A parser's own errors pass through; anything else (a bug, a library exception) is
    // labelled with the format so the message still says which file and which reader.
    throw asLoadError(name, error, `${entry.format} reader failed`);
  }
}
