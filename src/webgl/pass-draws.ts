import { OCTANTS } from '../core/orders';
import { OCTOSORT_UNIFORMS } from './chunks';
import type { DrawPlan } from './draw-plan';
import type { OctosortFeatures } from './features';
import { enableClipDistances, restoreClipDistances } from './clip-distance-state';

/** The octosort uniforms of one program (null where the program lacks one). */
export interface OctosortLocations {
  readonly cameraModel: WebGLUniformLocation | null;
  readonly clipMarginPerW: WebGLUniformLocation | null;
  readonly octants: WebGLUniformLocation | null;
  readonly windowToRay: WebGLUniformLocation | null;
  readonly rayTest: WebGLUniformLocation | null;
  /** The piece clip distances' margin (scene.vert's octosortPieceClipDistances; SceneDrawer's pieceClip), null where the program has none. */
  readonly pieceMarginPerW: WebGLUniformLocation | null;
}

/** Uniform locations per program, looked up once (programs are new objects after context loss). */
export class LocationCache {
  private readonly map = new WeakMap<WebGLProgram, OctosortLocations>();

  of(gl: WebGL2RenderingContext, program: WebGLProgram): OctosortLocations {
    let loc = this.map.get(program);
    if (!loc) {
      const at = (name: string) => gl.getUniformLocation(program, name);
      loc = {
        cameraModel: at(OCTOSORT_UNIFORMS.cameraModel),
        clipMarginPerW: at(OCTOSORT_UNIFORMS.clipMarginPerW),
        octants: at(OCTOSORT_UNIFORMS.octants),
        windowToRay: at(OCTOSORT_UNIFORMS.windowToRay),
        rayTest: at(OCTOSORT_UNIFORMS.rayTest),
        pieceMarginPerW: at('uPieceMarginPerW'),
      };
      this.map.set(program, loc);
    }
    return loc;
  }
}

/**
 * Where the orders are in the bound ELEMENT_ARRAY_BUFFER: order o (octant 0..7, or an
 * outside order's index) starts at byte baseBytes + o * 3T * indexBytes.
 */
export interface IndexLayout {
  readonly triangleCount: number;
  readonly indexBytes: 2 | 4;
  /** gl.UNSIGNED_SHORT or gl.UNSIGNED_INT. */
  readonly indexType: number;
  readonly baseBytes: number;
}

/**
 * Draw counts, byte offsets and octants of a plan's passes, and the issue of its clipped
 * passes. One per mesh (the scratch arrays are reused, so a frame allocates nothing).
 */
export class PassDraws {
  readonly counts = new Int32Array(OCTANTS);
  readonly offsets = new Int32Array(OCTANTS);
  readonly octants = new Int32Array(OCTANTS);

  /** Fills counts (indices), offsets (bytes) and octants for the plan's passes; returns how many. */
  layOut(plan: DrawPlan, layout: IndexLayout): number {
    const passes = plan.passes.passes;
    const T = layout.triangleCount, bytes = layout.indexBytes;
    for (let i = 0; i < passes.length; i++) {
      const pass = passes[i];
      this.counts[i] = pass.count * 3;
      this.offsets[i] = layout.baseBytes + (pass.octant * T + pass.first) * 3 * bytes;
      this.octants[i] = pass.octant;
    }
    return passes.length;
  }

  /**
   * Issues a clipped plan (after `layOut`) with the program in use, whose octosort uniforms
   * are `loc`, and the vertex array bound with the orders' buffer on ELEMENT_ARRAY_BUFFER.
   * Returns the draw calls.
   *
   * GL state: the 3 clip distances are enabled only around these draws and put back as they
   * were, as clip-distance-state.ts last knew them (global enables: one left on that a later
   * shader does not write is undefined);
   * octosort_rayTest is left at 0, so a plain draw of the same program by someone else (three's
   * own draw of an outside order) runs without the ray test.
   */
  drawClipped(gl: WebGL2RenderingContext, features: OctosortFeatures, loc: OctosortLocations, plan: DrawPlan, n: number, indexType: number, label: string, rayTest = true): number {
    if (!loc.windowToRay || !loc.octants) {
      throw new Error(`${label}: the program in use lacks ${OCTOSORT_UNIFORMS.windowToRay} or ${OCTOSORT_UNIFORMS.octants}: include OCTOSORT_VERTEX_CHUNK and OCTOSORT_FRAGMENT_CHUNK and call octosortVertex() and octosortKeepFragment()`);
    }
    const c = plan.view.cameraModel;
    if (loc.cameraModel) gl.uniform3f(loc.cameraModel, c[0], c[1], c[2]);
    if (loc.clipMarginPerW) gl.uniform1f(loc.clipMarginPerW, plan.clipMarginPerW);
    if (loc.rayTest) gl.uniform1i(loc.rayTest, rayTest ? 1 : 0);
    gl.uniformMatrix3fv(loc.windowToRay, false, plan.windowToRay);
    const clip0 = features.clipDistance0;
    // As last known per context, not asked each frame (a synchronous GPU wait in Chrome).
    const wasEnabled = clip0 !== null ? enableClipDistances(gl, clip0, 3) : 0;
    let calls: number;
    const multi = features.multiDrawExtension;
    if (multi) {
      gl.uniform1iv(loc.octants, this.octants);
      multi.multiDrawElementsWEBGL(gl.TRIANGLES, this.counts, 0, indexType, this.offsets, 0, n);
      calls = 1;
    } else {
      for (let i = 0; i < n; i++) {
        gl.uniform1i(loc.octants, this.octants[i]);
        gl.drawElements(gl.TRIANGLES, this.counts[i], indexType, this.offsets[i]);
      }
      calls = n;
    }
    if (clip0 !== null) restoreClipDistances(gl, clip0, 3, wasEnabled);
    if (loc.rayTest) gl.uniform1i(loc.rayTest, 0);
    return calls;
  }
}
