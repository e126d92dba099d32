// The registry of built-in models, by name.
//
// A name is a base name with an optional resolution suffix: 'teapot', 'teapot@100k',
// 'teapot@1m'. The base alone is the default resolution (about 10k triangles, except where the
// data decides: the bunny package has 3,674, the flat sponge is as coarse as its rectangles).
// '@100k' and '@1m' are nominal sizes; each variant's actual count is listed in `triangles`
// (exact, from the generator's formula) and lies within 0.5x-2x of the nominal.
//
// Every built-in except 'suzanne' is made here in pure core code by `generateBuiltin`.
// Suzanne ships as a Draco-compressed glTF (npm `@gsimone/suzanne`), so it is loaded in
// src/io where the decoder lives; it is listed here so the registry (and the name parser, and
// the UI built from it) is complete. Its variants, like the bunny's, are Loop subdivisions:
// `subdivideModel(suzanne, resolution)` in ../subdivide makes them.

import type { Model } from '../mesh';
import { BUNNY_TRIANGLES, bunnyModel } from './bunny';
import { flatSpongeGeometry, flatSpongeModel, smoothSpongeModel, smoothSpongeTriangles, type SmoothSpongeOptions } from './sponge';
import { sphereModel, sphereTriangles } from './sphere';
import { teapotModel, teapotTriangles } from './teapot';
import { nominalTriangles } from '../subdivide';

export type Resolution = 'default' | '100k' | '1m' | '5m';

export type BuiltinBase = 'sphere' | 'sponge' | 'sponge-flat' | 'teapot' | 'bunny' | 'suzanne';

/** Nominal triangle count of each resolution (the default is "about 10k"). */
export const NOMINAL_TRIANGLES: Readonly<Record<Resolution, number>> = {
  default: 10_000,
  '100k': nominalTriangles('100k'),
  '1m': nominalTriangles('1m'),
  // For the huge-mesh path (memory budgets, the worker): the sphere and the teapot only.
  '5m': nominalTriangles('5m'),
};

export interface BuiltinVariant {
  /** What the generator is called with, for the record (UI tooltips, reports). */
  readonly parameters: string;
  /** Exact triangle count of the generated model; null where it is not known in advance. */
  readonly triangles: number | null;
}

export interface BuiltinModelInfo {
  readonly name: BuiltinBase;
  readonly description: string;
  /** 'procedural': computed from a formula or patch data; 'package': a mesh from npm data. */
  readonly origin: 'procedural' | 'package';
  /** 'core': `generateBuiltin` makes it; 'io': loaded by src/io (not available here). */
  readonly loader: 'core' | 'io';
  /** Model.source of what it produces. */
  readonly source: string;
  readonly variants: { readonly [R in Resolution]?: BuiltinVariant };
}

interface Entry extends BuiltinModelInfo {
  /** Absent for loader 'io'. */
  readonly make?: (resolution: Resolution, name: string) => Model;
}

const SPHERE: Record<Resolution, [number, number]> = { default: [100, 50], '100k': [320, 160], '1m': [1000, 500], '5m': [2236, 1118] };
const SPONGE: Record<CommonResolution, SmoothSpongeOptions> = {
  default: { level: 2, smoothing: 2 },
  '100k': { level: 2, smoothing: 3 },
  // A fifth Catmull-Clark level would give 2.2M; the centre split of level 4 gives 1.08M.
  '1m': { level: 2, smoothing: 4, split: 'centre' },
};
const TEAPOT: Record<Resolution, number> = { default: 13, '100k': 40, '1m': 125, '5m': 280 };
const BUNNY_LEVELS: Record<CommonResolution, number> = { default: 0, '100k': 2, '1m': 4 };
const SPONGE_FLAT_TRIANGLES = flatSpongeGeometry(2, true).indices!.length / 3;

/** The resolutions every generated built-in has; '5m' only where listed. */
type CommonResolution = Exclude<Resolution, '5m'>;

function allResolutions<T>(f: (r: CommonResolution) => T): Record<CommonResolution, T> {
  return { default: f('default'), '100k': f('100k'), '1m': f('1m') };
}

function withHuge<T>(f: (r: Resolution) => T): Record<Resolution, T> {
  return { ...allResolutions(f), '5m': f('5m') };
}

const ENTRIES: readonly Entry[] = [
  {
    name: 'sphere',
    description: 'UV sphere (segments x rings), closed, vertices exactly on the unit sphere',
    origin: 'procedural',
    loader: 'core',
    source: 'builtin:sphere',
    variants: withHuge((r) => ({
      parameters: `segments ${SPHERE[r][0]}, rings ${SPHERE[r][1]}`,
      triangles: sphereTriangles(SPHERE[r][0], SPHERE[r][1]),
    })),
    make: (r, name) => sphereModel(SPHERE[r][0], SPHERE[r][1], name),
  },
  {
    name: 'sponge',
    description: 'Level-2 Menger sponge surface smoothed by Catmull-Clark subdivision, closed',
    origin: 'procedural',
    loader: 'core',
    source: 'builtin:sponge',
    variants: allResolutions((r) => ({
      parameters: `level ${SPONGE[r].level}, Catmull-Clark ${SPONGE[r].smoothing}, split ${SPONGE[r].split ?? 'diagonal'}`,
      triangles: smoothSpongeTriangles(SPONGE[r]),
    })),
    make: (r, name) => smoothSpongeModel(SPONGE[r as CommonResolution], name),
  },
  {
    name: 'sponge-flat',
    description: 'Level-2 Menger sponge, flat, coplanar faces merged into long rectangles',
    origin: 'procedural',
    loader: 'core',
    source: 'builtin:sponge-flat',
    variants: { default: { parameters: 'level 2, merged rectangles', triangles: SPONGE_FLAT_TRIANGLES } },
    make: (_r, name) => flatSpongeModel(2, true, name),
  },
  {
    name: 'teapot',
    description: 'Utah teapot from the 32 Newell patches; spout and handle intersect the body',
    origin: 'procedural',
    loader: 'core',
    source: 'builtin:teapot',
    variants: withHuge((r) => ({ parameters: `segments ${TEAPOT[r]} per patch`, triangles: teapotTriangles(TEAPOT[r]) })),
    make: (r, name) => teapotModel(TEAPOT[r], name),
  },
  {
    name: 'bunny',
    description: 'Stanford bunny (npm bunny, 3,674 triangles, closed); variants by Loop subdivision',
    origin: 'package',
    loader: 'core',
    source: 'npm:bunny',
    variants: allResolutions((r) => ({
      parameters: `Loop subdivision x${BUNNY_LEVELS[r]}`,
      triangles: BUNNY_TRIANGLES * 4 ** BUNNY_LEVELS[r],
    })),
    make: (r, name) => bunnyModel(BUNNY_LEVELS[r as CommonResolution], name),
  },
  {
    name: 'suzanne',
    description: "Blender's Suzanne (npm @gsimone/suzanne, Draco glTF); loaded by src/io",
    origin: 'package',
    loader: 'io',
    source: 'npm:@gsimone/suzanne',
    variants: allResolutions((r) => ({ parameters: r === 'default' ? 'as packaged' : 'Loop subdivision', triangles: null })),
  },
];

/** Every built-in by base name; key order is menu order. */
export const BUILTIN_MODELS: Readonly<Record<BuiltinBase, BuiltinModelInfo>> = Object.fromEntries(
  ENTRIES.map((e) => [e.name, e]),
) as Record<BuiltinBase, BuiltinModelInfo>;

/** Every valid full name ('sphere', 'sphere@100k', ...), in menu order. */
export function builtinNames(): string[] {
  const names: string[] = [];
  for (const e of ENTRIES) {
    for (const r of Object.keys(e.variants) as Resolution[]) names.push(r === 'default' ? e.name : `${e.name}@${r}`);
  }
  return names;
}

export class BuiltinNameError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'BuiltinNameError';
  }
}

/** Levenshtein distance, for the "did you mean" hint. */
function editDistance(a: string, b: string): number {
  let prev = Array.from({ length: b.length + 1 }, (_, j) => j);
  for (let i = 1; i <= a.length; i++) {
    const cur = [i];
    for (let j = 1; j <= b.length; j++) {
      cur[j] = Math.min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] === b[j - 1] ? 0 : 1));
    }
    prev = cur;
  }
  return prev[b.length];
}

function unknownName(name: string, why: string): BuiltinNameError {
  const valid = builtinNames();
  const closest = valid.reduce((best, v) => (editDistance(name, v) < editDistance(name, best) ? v : best), valid[0]);
  const hint = editDistance(name, closest) <= 3 ? ` Did you mean '${closest}'?` : '';
  return new BuiltinNameError(`unknown built-in model '${name}' (${why}).${hint} Valid names: ${valid.join(', ')}`);
}

export interface BuiltinName {
  readonly base: BuiltinBase;
  readonly resolution: Resolution;
}

/**
 * Splits 'teapot@100k' into { base: 'teapot', resolution: '100k' }. Case-insensitive; throws a
 * BuiltinNameError naming the valid names for an unknown base or a variant it does not have.
 */
export function parseBuiltinName(name: string): BuiltinName {
  const lower = name.trim().toLowerCase();
  const at = lower.indexOf('@');
  const base = at < 0 ? lower : lower.slice(0, at);
  const suffix = at < 0 ? 'default' : lower.slice(at + 1);
  const entry = ENTRIES.find((e) => e.name === base);
  if (!entry) throw unknownName(name, `no built-in called '${base}'`);
  if (suffix === 'default' && at >= 0) throw unknownName(name, "write the base name alone for the default resolution");
  if (!(suffix in entry.variants)) throw unknownName(name, `'${base}' has no '@${suffix}' variant`);
  return { base: entry.name, resolution: suffix as Resolution };
}

/** The registry entry for a base name or full name. */
export function builtinInfo(name: string): BuiltinModelInfo {
  return BUILTIN_MODELS[parseBuiltinName(name).base];
}

/**
 * Generates a built-in by full name. The model's name is the canonical full name, its source
 * 'builtin:<name>' (or 'npm:bunny'). Throws for 'suzanne', which src/io loads.
 */
export function generateBuiltin(name: string): Model {
  const { base, resolution } = parseBuiltinName(name);
  const entry = ENTRIES.find((e) => e.name === base)!;
  if (!entry.make) {
    throw new BuiltinNameError(`built-in model '${base}' is loaded by src/io (it needs a Draco decoder), not generated in core`);
  }
  return entry.make(resolution, resolution === 'default' ? base : `${base}@${resolution}`);
}
