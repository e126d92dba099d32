import type { FrameCounters } from '../core/counters';
import type { Mat4, Vec3 } from '../core/vec';
import type { Capabilities, GlContext } from '../gl/context';
import type { GpuMesh } from '../gl/gpu-mesh';

/** What a GPU memory estimate needs to know of a mesh. */
export interface MeshSize {
  readonly triangles: number;
  readonly vertices: number;
  /**
   * Pieces of the split the model carries (PreparedModel.pieces, one per triangle), which a
   * raster-neutral draw streams as vertices of their own; absent when it carries none.
   */
  readonly pieces?: number;
}

/**
 * 'lit' and 'position' are the user-facing shadings; 'count' is a measuring mode (see
 * shade.glsl): each fragment adds 1 to the red channel, so tests can count fragments.
 */
export type ShadingMode = 'lit' | 'position' | 'count';

/** Everything about one frame that is the same for every object. */
export interface Frame {
  readonly view: Mat4;
  readonly projection: Mat4;
  /** World-space camera position. */
  readonly eye: Vec3;
  readonly alpha: number;
  readonly shading: ShadingMode;
  /** Opaque background colour, 0..1. Methods composite over the target; the caller clears it. */
  readonly background: Vec3;
}

/** A placed mesh as the methods draw it: `modelMatrix` maps model space to world space. */
export interface RenderObject {
  readonly name: string;
  readonly mesh: GpuMesh;
  readonly modelMatrix: Mat4;
}

/** Where a method draws: `framebuffer` null is the canvas. */
export interface RenderTarget {
  readonly framebuffer: WebGLFramebuffer | null;
  readonly width: number;
  readonly height: number;
}

/**
 * One transparency method (DESIGN.md). `render` composites the objects, in the order given
 * (already sorted back to front at object level), over whatever the target holds, with
 * premultiplied "over" semantics; it sets its complete GL state for every pass.
 */
export interface TransparencyMethod {
  readonly id: string;
  /** One-time per mesh: precomputed orders, buffers. Idempotent. */
  prepare(mesh: GpuMesh): void;
  /** Frees what prepare made for this mesh, which is going away. Idempotent; a no-op for an unknown mesh. */
  release(mesh: GpuMesh): void;
  /** Size-dependent targets. Called before the first render and on every size change. */
  resize(width: number, height: number): void;
  render(frame: Frame, objects: readonly RenderObject[], target: RenderTarget): FrameCounters;
  /** GPU bytes this method holds beyond the shared meshes (targets, extra index buffers). */
  readonly byteLength: number;
  /** Idempotent. */
  dispose(): void;
}

export type MethodOptions = Record<string, string | number | boolean>;

export interface MethodDescriptor {
  readonly id: string;
  readonly label: string;
  readonly description: string;
  /** Why this method cannot run with these capabilities, or null when it can. */
  unavailableReason(caps: Capabilities): string | null;
  create(ctx: GlContext, options?: MethodOptions): TransparencyMethod;
  /**
   * GPU bytes `prepare` will allocate for a mesh of this size beyond the shared mesh (its own
   * index buffers, soups), computed before allocating so a budget can refuse a mesh first
   * (src/methods/gpu-budget.ts). Absent: nothing per mesh.
   */
  meshBytes?(size: MeshSize, options?: MethodOptions): number;
}
