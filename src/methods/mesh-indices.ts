import { GpuBuffer } from '../gl/buffer';
import type { GlContext } from '../gl/context';
import type { GpuMesh } from '../gl/gpu-mesh';
import { VertexArray } from '../gl/vertex-array';

export interface MeshIndices<T> {
  readonly indices: GpuBuffer;
  /** The mesh's shared vertex buffer with this method's index buffer. */
  readonly vertexArray: VertexArray;
  /** Whatever else the method keeps per mesh (a sorter, the fixed orders). */
  readonly data: T;
}

/**
 * A method's own index buffer per mesh (the dynamic sorted order, the 8 fixed orders), over
 * the mesh's shared vertices. Owns them: byteLength sums them, dispose frees them.
 */
export class MeshIndexBuffers<T> {
  private readonly entries = new Map<GpuMesh, MeshIndices<T>>();

  constructor(private readonly ctx: GlContext, private readonly owner: string) {}

  has(mesh: GpuMesh): boolean {
    return this.entries.has(mesh);
  }

  add(mesh: GpuMesh, indices: Uint16Array | Uint32Array, data: T, usage: 'static' | 'dynamic' = 'static'): MeshIndices<T> {
    const label = `${this.owner}:${mesh.model.name}#${mesh.id}`;
    const buffer = new GpuBuffer(this.ctx, `${label}:indices`, 'index', indices, usage);
    const entry = { indices: buffer, vertexArray: new VertexArray(this.ctx, `${label}:vao`, mesh.vertices, buffer), data };
    this.entries.set(mesh, entry);
    return entry;
  }

  /** Frees one mesh's buffers; returns its method data (to release too), or undefined. */
  release(mesh: GpuMesh): T | undefined {
    const e = this.entries.get(mesh);
    if (!e) return undefined;
    e.vertexArray.dispose();
    e.indices.dispose();
    this.entries.delete(mesh);
    return e.data;
  }

  get(mesh: GpuMesh): MeshIndices<T> {
    const e = this.entries.get(mesh);
    if (!e) throw new Error(`${this.owner}: mesh '${mesh.model.name}' was not prepared`);
    return e;
  }

  /** Visits every mesh's method data (e.g. to release what it holds). */
  forEach(visit: (data: T, mesh: GpuMesh) => void): void {
    for (const [mesh, e] of this.entries) visit(e.data, mesh);
  }

  get byteLength(): number {
    let n = 0;
    for (const e of this.entries.values()) n += e.indices.byteLength;
    return n;
  }

  dispose(): void {
    for (const e of this.entries.values()) {
      e.vertexArray.dispose();
      e.indices.dispose();
    }
    this.entries.clear();
  }
}

/** Binds a method's target for its passes. */
export function bindTarget(gl: WebGL2RenderingContext, target: { framebuffer: WebGLFramebuffer | null; width: number; height: number }): void {
  gl.bindFramebuffer(gl.FRAMEBUFFER, target.framebuffer);
  gl.viewport(0, 0, target.width, target.height);
}
