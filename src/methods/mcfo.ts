import { emptyCounters, type FrameCounters } from '../core/counters';
import { fixedOrdersFor, OCTANTS } from '../core/orders';
import type { GlContext } from '../gl/context';
import type { GpuMesh } from '../gl/gpu-mesh';
import { Program } from '../gl/program';
import { applyPassState, premultipliedOver } from '../gl/state';
import shadeGlsl from '../gl/shaders/shade.glsl?raw';
import octantVert from '../gl/shaders/octant.vert?raw';
import octantDiscardFrag from '../gl/shaders/octant-discard.frag?raw';
import { bindTarget, MeshIndexBuffers } from './mesh-indices';
import { ObjectUniforms, setShadingUniforms } from './object-uniforms';
import type { Frame, MethodDescriptor, RenderObject, RenderTarget, TransparencyMethod } from './types';

/**
 * Method `mcfo` — Multiple Clipped Fixed Ordering exactly as published (report 5.4): eight
 * precomputed orders (triangles by s·centroid, largest first, for s in {±1}^3), and every
 * frame eight full passes per object, each discarding fragments outside its octant around
 * the model-space camera. No culling of any kind: the faithful baseline.
 *
 * The eight orders live back to back in one index buffer (order o at byte offset
 * o * 3T * indexBytes) rather than eight buffers: the same GPU work, one binding.
 */
export class McfoMethod implements TransparencyMethod {
  readonly id = 'mcfo';
  private readonly program: Program;
  private readonly uniforms = new ObjectUniforms();
  private readonly meshes: MeshIndexBuffers<null>;

  constructor(private readonly ctx: GlContext) {
    this.program = new Program(ctx, 'mcfo', { vertex: `${shadeGlsl}\n${octantVert}`, fragment: octantDiscardFrag });
    this.meshes = new MeshIndexBuffers(ctx, 'mcfo');
  }

  get byteLength(): number {
    return this.meshes.byteLength;
  }

  prepare(mesh: GpuMesh): void {
    if (this.meshes.has(mesh)) return;
    this.meshes.add(mesh, mesh.narrow(fixedOrdersFor(mesh.model).indices), null);
  }

  release(mesh: GpuMesh): void {
    this.meshes.release(mesh);
  }

  resize(): void {}

  render(frame: Frame, objects: readonly RenderObject[], target: RenderTarget): FrameCounters {
    const gl = this.ctx.gl;
    const counters = emptyCounters();
    bindTarget(gl, target);
    applyPassState(gl, premultipliedOver(gl));
    this.program.use();
    for (const o of objects) {
      const ordered = this.meshes.get(o.mesh);
      const u = this.uniforms.updateFor(frame, o);
      setShadingUniforms(this.program, frame, u);
      this.program.vec3('uCameraModel', u.cameraModel[0], u.cameraModel[1], u.cameraModel[2]);
      ordered.vertexArray.bind();
      const count = o.mesh.triangleCount * 3;
      for (let octant = 0; octant < OCTANTS; octant++) {
        this.program.vec3('uOctant', octant & 1, (octant >> 1) & 1, (octant >> 2) & 1);
        gl.drawElements(gl.TRIANGLES, count, o.mesh.indexType, octant * count * o.mesh.indexBytes);
        counters.drawCalls++;
        counters.triangles += o.mesh.triangleCount;
      }
    }
    gl.bindVertexArray(null);
    counters.passes = OCTANTS;
    return counters;
  }

  dispose(): void {
    this.meshes.dispose();
    this.program.dispose();
  }
}

export const mcfoMethod: MethodDescriptor = {
  id: 'mcfo',
  label: 'Fixed orders, as published (MCFO, 8 passes)',
  description: 'Eight precomputed triangle orders; eight passes per object, each discarding fragments outside its octant.',
  unavailableReason: () => null,
  create: (ctx) => new McfoMethod(ctx),
};
