/**
 * Which WebGL2 extensions octosort's draws use on this context, and the shader prelude that
 * goes with them. An app compiles its shaders with `vertexPrelude` (right after `#version`),
 * so the prelude must be known before the orders exist (they come from a worker later):
 * hence a function of the context alone, which OctosortDrawer calls with the same options.
 */
export interface OctosortFeatureOptions {
  /** 'auto' (default) clips with gl_ClipDistance where WEBGL_clip_cull_distance exists, else by fragment discard. */
  readonly clip?: 'auto' | 'distance' | 'discard';
  /** 'auto' (default) issues one multi-draw per object where WEBGL_multi_draw exists. */
  readonly multiDraw?: 'auto' | 'on' | 'off';
}

export interface OctosortFeatures {
  /** Octant passes are clipped with three gl_ClipDistance planes (else the ray test alone discards). */
  readonly clipDistance: boolean;
  /** All passes of an object are one multiDrawElementsWEBGL call (gl_DrawID picks the octant). */
  readonly multiDraw: boolean;
  /** `#extension` and `#define` lines for the vertex shader, to insert right after `#version 300 es`. */
  readonly vertexPrelude: string;
  /** GL enum of CLIP_DISTANCE0_WEBGL (the 3 planes are it, +1, +2), when clipDistance. */
  readonly clipDistance0: number | null;
  /** The WEBGL_multi_draw extension object, when multiDraw. */
  readonly multiDrawExtension: MultiDrawExtension | null;
}

/** The part of WEBGL_multi_draw octosort calls. */
export interface MultiDrawExtension {
  multiDrawElementsWEBGL(mode: number, counts: Int32Array, countsOffset: number, type: number, offsets: Int32Array, offsetsOffset: number, drawCount: number): void;
}

export class OctosortFeatureError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'OctosortFeatureError';
  }
}

/** Detects (and enables) the extensions; throws OctosortFeatureError when one that was demanded ('distance', 'on') is missing. */
export function octosortFeatures(gl: WebGL2RenderingContext, options: OctosortFeatureOptions = {}): OctosortFeatures {
  const clip = options.clip ?? 'auto';
  const multi = options.multiDraw ?? 'auto';
  const clipExt = clip === 'discard' ? null : gl.getExtension('WEBGL_clip_cull_distance');
  // Three planes, one per axis; every implementation of the extension has at least 8.
  const clipDistance = clipExt !== null && (gl.getParameter(clipExt.MAX_CLIP_DISTANCES_WEBGL) as number) >= 3;
  if (clip === 'distance' && !clipDistance) throw new OctosortFeatureError('octosort: clip=distance needs WEBGL_clip_cull_distance, which this context does not have');
  const multiExt = multi === 'off' ? null : (gl.getExtension('WEBGL_multi_draw') as MultiDrawExtension | null);
  if (multi === 'on' && !multiExt) throw new OctosortFeatureError('octosort: multiDraw=on needs WEBGL_multi_draw, which this context does not have');
  const lines: string[] = [];
  // #extension lines must precede every declaration, so the prelude goes right after #version.
  if (multiExt) lines.push('#extension GL_ANGLE_multi_draw : require', '#define OCTOSORT_MULTI_DRAW 1');
  if (clipDistance) lines.push('#extension GL_ANGLE_clip_cull_distance : require', '#define OCTOSORT_CLIP_DISTANCE 1');
  return {
    clipDistance,
    multiDraw: multiExt !== null,
    vertexPrelude: lines.join('\n'),
    clipDistance0: clipDistance && clipExt ? (clipExt.CLIP_DISTANCE0_WEBGL as number) : null,
    multiDrawExtension: multiExt,
  };
}
