// The demo's user-facing settings: one plain object that the menu edits, the URL mirrors and
// the renderer reads. Validation lives here so that the URL, the menu and the test hook all
// accept exactly the same values.
import { SPLIT_MODES, type SplitMode } from '../src/core/prepared-model';
import type { BackgroundName } from './render-api';

export const CAMERA_MODES = ['orbit', 'orbit-auto', 'free', 'test'] as const;
export type CameraMode = (typeof CAMERA_MODES)[number];

/** Menu labels, as the report names the modes (section 4.2). */
export const CAMERA_MODE_LABELS: Readonly<Record<CameraMode, string>> = {
  orbit: 'Orbit',
  'orbit-auto': 'Orbit Auto',
  free: 'Free',
  test: 'Test',
};

export const SHADINGS = ['lit', 'position'] as const;
export type DemoShading = (typeof SHADINGS)[number];

export const MAX_LOAD = 100;

/** Menu labels of the preprocessing modes (src/core/split). */
export const SPLIT_LABELS: Readonly<Record<SplitMode, string>> = {
  none: 'none',
  long: 'split long triangles',
  intersections: 'split intersections',
  all: 'split both',
};

export interface Settings {
  method: string;
  camera: CameraMode;
  /** 0..1, the alpha of every object. */
  alpha: number;
  /** 1..MAX_LOAD: the scene is drawn this many times per frame (report 6.1). */
  load: number;
  scene: string;
  shading: DemoShading;
  /** Preprocessing of every model for fixed orders: splitting long / intersecting triangles. */
  prepare: SplitMode;
  bg: BackgroundName;
  /** Split view against the ground truth with the live error figure. */
  compare: boolean;
  /** Error heat map over the compare view. */
  heatmap: boolean;
}

/** The report's evaluation settings (6.1) where it names them; octosort as the method. */
export function defaultSettings(): Settings {
  return {
    method: 'octosort',
    camera: 'orbit',
    alpha: 0.5,
    load: 1,
    scene: 'default',
    shading: 'lit',
    prepare: 'none',
    bg: 'dark',
    compare: false,
    heatmap: true,
  };
}

/** What the validators need to know about this page: the methods and scenes it has. */
export interface SettingsDomain {
  /** Method ids this browser can run. */
  methods: readonly string[];
  scenes: readonly string[];
}

export type SettingKey = keyof Settings;

/**
 * The listed method a spec names: the spec itself, or a listed one with more options after a
 * '/' (`octosort:scope=scene/sceneBudgetMB=512`: a URL can tune a menu entry), else null.
 */
export function listedMethod(spec: string, methods: readonly string[]): string | null {
  if (methods.includes(spec)) return spec;
  return methods.find((m) => m.includes(':') && spec.startsWith(`${m}/`) && /^[A-Za-z]+=[^/]+(\/[A-Za-z]+=[^/]+)*$/.test(spec.slice(m.length + 1))) ?? null;
}

/**
 * Parses one setting from its text form (URL parameter), or returns null when the text is not
 * a valid value. Numbers outside their range are invalid rather than clamped: a URL that says
 * load=1000 was probably not meant as load=100.
 */
export function parseSetting<K extends SettingKey>(key: K, text: string, domain: SettingsDomain): Settings[K] | null {
  const pick = <T extends string>(allowed: readonly T[]): T | null => ((allowed as readonly string[]).includes(text) ? (text as T) : null);
  const flag = (): boolean | null => (text === '1' || text === 'true' ? true : text === '0' || text === 'false' ? false : null);
  let v: Settings[SettingKey] | null;
  switch (key) {
    case 'method':
      v = listedMethod(text, domain.methods) ? text : null;
      break;
    case 'camera':
      v = pick(CAMERA_MODES);
      break;
    case 'alpha': {
      const n = text.trim() === '' ? NaN : Number(text);
      v = Number.isFinite(n) && n >= 0 && n <= 1 ? n : null;
      break;
    }
    case 'load': {
      const n = Number(text);
      v = Number.isInteger(n) && n >= 1 && n <= MAX_LOAD ? n : null;
      break;
    }
    case 'scene':
      v = pick(domain.scenes);
      break;
    case 'shading':
      v = pick(SHADINGS);
      break;
    case 'prepare':
      v = pick(SPLIT_MODES);
      break;
    case 'bg':
      v = pick(['dark', 'light'] as const);
      break;
    case 'compare':
    case 'heatmap':
      v = flag();
      break;
    default:
      v = null;
  }
  return v as Settings[K] | null;
}

export function formatSetting(key: SettingKey, value: Settings[SettingKey]): string {
  if (typeof value === 'boolean') return value ? '1' : '0';
  if (key === 'alpha') return String(+(value as number).toFixed(3));
  return String(value);
}

/**
 * Settings whose change makes the running averages meaningless (report 4.4: "since page load
 * or the most recent change of settings relevant to performance"). Only the background and the
 * heat map leave the work per frame unchanged.
 */
export function affectsPerformance(key: SettingKey): boolean {
  return key !== 'bg' && key !== 'heatmap';
}
