import { emptyCounters, type FrameCounters } from '../core/counters';
import { TriangleSorter } from '../core/sort/triangle-keys';
import type { GlContext } from '../gl/context';
import type { GpuMesh } from '../gl/gpu-mesh';
import { Program } from '../gl/program';
import { applyPassState, premultipliedOver } from '../gl/state';
import { bindTarget, MeshIndexBuffers } from './mesh-indices';
import { UNSORTED_PROGRAM } from './none';
import { ObjectUniforms, setShadingUniforms } from './object-uniforms';
import type { Frame, MethodDescriptor, RenderObject, RenderTarget, TransparencyMethod } from './types';

/**
 * Method `sort` (report 5.2): every frame, every object's triangles sorted by squared
 * distance from the model-space camera to their centroids, farthest first, with an LSD
 * radix sort over typed arrays, and written into a dynamic index buffer. The honest strong
 * baseline: exact wherever a triangle order can be, and the CPU pays per frame.
 */
export class TriangleSortMethod implements TransparencyMethod {
  readonly id = 'sort';
  private readonly program: Program;
  private readonly uniforms = new ObjectUniforms();
  private readonly meshes: MeshIndexBuffers<TriangleSorter>;

  constructor(private readonly ctx: GlContext) {
    this.program = new Program(ctx, 'sort', UNSORTED_PROGRAM);
    this.meshes = new MeshIndexBuffers(ctx, 'sort');
  }

  get byteLength(): number {
    return this.meshes.byteLength;
  }

  prepare(mesh: GpuMesh): void {
    if (this.meshes.has(mesh)) return;
    const sorter = new TriangleSorter(mesh.model.mesh);
    // The sorter writes the same narrow typed array every frame; the buffer is sized once.
    this.meshes.add(mesh, sorter.indices, sorter, 'dynamic');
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
      const sorted = this.meshes.get(o.mesh);
      const u = this.uniforms.updateFor(frame, o);
      sorted.indices.update(sorted.data.sort(u.cameraModel));
      setShadingUniforms(this.program, frame, u);
      sorted.vertexArray.bind();
      gl.drawElements(gl.TRIANGLES, o.mesh.triangleCount * 3, o.mesh.indexType, 0);
      counters.drawCalls++;
      counters.triangles += o.mesh.triangleCount;
    }
    gl.bindVertexArray(null);
    counters.passes = 1;
    return counters;
  }

  dispose(): void {
    this.meshes.dispose();
    this.program.dispose();
  }
}

export const sortMethod: MethodDescriptor = {
  id: 'sort',
  label: 'Per-frame triangle sort (CPU)',
  description: 'Radix-sorts every triangle by centroid distance each frame, farthest first, and re-uploads the index buffer.',
  unavailableReason: () => null,
  create: (ctx) => new TriangleSortMethod(ctx),
};
