import { mat4 } from 'gl-matrix';
import type { Vec3 } from './vec';

/**
 * The per-object matrices that the pass plan and the shaders need, from an object's model
 * matrix and the frame's view and projection (column-major, as WebGL and gl-matrix store
 * them). One instance is reused for every object so a frame allocates nothing.
 */
export class ObjectView {
  /** view * model. */
  readonly modelView = mat4.create() as Float32Array;
  /** projection * view * model: model space to clip space. */
  readonly mvp = mat4.create() as Float32Array;
  /** The camera in this object's model space: the translation of inverse(view * model). */
  readonly cameraModel: Vec3 = [0, 0, 0];
  private readonly inverse = mat4.create();

  /**
   * Recomputes the matrices. A singular model-view (a zero scale) keeps the previous camera:
   * such an object has no area on screen, and the plan then culls it by the frustum.
   */
  update(modelMatrix: ArrayLike<number>, viewMatrix: ArrayLike<number>, projectionMatrix: ArrayLike<number>): this {
    mat4.multiply(this.modelView, viewMatrix as mat4, modelMatrix as mat4);
    mat4.multiply(this.mvp, projectionMatrix as mat4, this.modelView);
    if (mat4.invert(this.inverse, this.modelView)) {
      this.cameraModel[0] = this.inverse[12];
      this.cameraModel[1] = this.inverse[13];
      this.cameraModel[2] = this.inverse[14];
    }
    return this;
  }
}
