import { mat4 } from 'gl-matrix';
import type { Mat4, Vec3 } from './vec';

/**
 * Per-object matrices every method needs, on every backend. One instance per method, reused
 * every object, so the render loop allocates nothing. Float32 like the uniforms uploaded, so
 * the plan (core/plan.ts) sees exactly the matrix the vertex stage uses.
 */
export class ObjectMatrices {
  readonly modelView = mat4.create() as Float32Array;
  /** Model -> clip, WebGL depth convention ([-w, w]); WebGPU remaps z in its vertex stage. */
  readonly mvp = mat4.create() as Float32Array;
  private readonly inverse = mat4.create();
  /** The camera in this object's model space (translation of inverse(view * model)). */
  readonly cameraModel: Vec3 = [0, 0, 0];

  update(frame: { readonly view: Mat4; readonly projection: Mat4 }, object: { readonly modelMatrix: Mat4 }): this {
    mat4.multiply(this.modelView, frame.view as mat4, object.modelMatrix as mat4);
    mat4.multiply(this.mvp, frame.projection as mat4, this.modelView);
    if (mat4.invert(this.inverse, this.modelView)) {
      this.cameraModel[0] = this.inverse[12];
      this.cameraModel[1] = this.inverse[13];
      this.cameraModel[2] = this.inverse[14];
    }
    return this;
  }
}
