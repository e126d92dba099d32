import { ObjectView } from './object-view';
import type { Mat4 } from './vec';

/**
 * ObjectView fed from a frame (its view and projection) and an object (its model matrix):
 * the per-object matrices of every method on every backend (WebGL2 src/methods, WebGPU
 * src/webgpu). Float32 like the uniforms uploaded, so the plan sees exactly the matrix the
 * vertex stage uses. One instance per method, reused every object.
 */
export class ObjectMatrices extends ObjectView {
  updateFor(frame: { readonly view: Mat4; readonly projection: Mat4 }, object: { readonly modelMatrix: Mat4 }): this {
    return this.update(object.modelMatrix, frame.view, frame.projection);
  }
}
