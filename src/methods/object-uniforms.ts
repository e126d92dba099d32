import { ObjectMatrices } from '../core/object-matrices';
import type { ObjectView } from '../core/object-view';
import type { Program } from '../gl/program';
import type { FrameCounters } from '../core/counters';
import type { Frame, RenderObject } from './types';

/** Per-object matrices every method needs: core's ObjectMatrices, shared with the WebGPU methods. */
export { ObjectMatrices as ObjectUniforms };
type ObjectUniforms = ObjectMatrices;

const SHADING_CODE = { lit: 0, position: 1, count: 2 } as const;

/** Uploads the shared shading uniforms (shade.glsl) for one object. */
export function setShadingUniforms(program: Program, frame: Frame, u: Pick<ObjectView, 'modelView'>): void {
  program.mat4('uModelView', u.modelView);
  program.mat4('uProjection', frame.projection);
  program.float('uAlpha', frame.alpha);
  program.int('uShading', SHADING_CODE[frame.shading]);
}

/**
 * Draws every object once, in the given order, with each mesh's own (stored-order) indices and
 * the program already in use: the geometry pass of `none`, `wboit` and the peeling methods.
 * Uploads each object's shading uniforms; counts one draw call per object.
 */
export function drawObjects(gl: WebGL2RenderingContext, program: Program, uniforms: ObjectUniforms, frame: Frame, objects: readonly RenderObject[], counters: FrameCounters): void {
  for (const o of objects) {
    setShadingUniforms(program, frame, uniforms.updateFor(frame, o));
    o.mesh.vertexArray.bind();
    gl.drawElements(gl.TRIANGLES, o.mesh.triangleCount * 3, o.mesh.indexType, 0);
    counters.drawCalls++;
    counters.triangles += o.mesh.triangleCount;
  }
  gl.bindVertexArray(null);
}
