import { GpuBuffer } from '../gl/buffer';
import type { GlContext } from '../gl/context';
import type { GpuMesh } from '../gl/gpu-mesh';
import { VertexArray, VERTEX_STRIDE } from '../gl/vertex-array';

export interface TriangleSoup {
  readonly vertices: GpuBuffer;
  readonly vertexArray: VertexArray;
  readonly triangleCount: number;
}

/**
 * A mesh without its index buffer: three vertices of its own per triangle, in the mesh's
 * stored triangle order, drawn with drawArrays. Why: WebGL2 shaders have no gl_PrimitiveID,
 * and in an indexed draw gl_VertexID is the vertex index, which triangles share. Drawn as a
 * soup, gl_VertexID / 3 is the triangle's index, the identity `peel` needs to tell apart two
 * fragments at exactly equal depth. Cost: 3 x 24 bytes per triangle instead of the shared
 * vertices plus 3 indices (about 3x the mesh's memory), paid only by the ground truth.
 */
export class TriangleSoups {
  private readonly entries = new Map<GpuMesh, TriangleSoup>();

  constructor(private readonly ctx: GlContext, private readonly owner: string) {}

  add(mesh: GpuMesh): TriangleSoup {
    const existing = this.entries.get(mesh);
    if (existing) return existing;
    const { positions, normals, indices } = mesh.model.mesh;
    const floatsPerVertex = VERTEX_STRIDE / 4;
    const interleaved = new Float32Array(indices.length * floatsPerVertex);
    for (let k = 0; k < indices.length; k++) {
      const v = indices[k] * 3, o = k * floatsPerVertex;
      interleaved[o] = positions[v];
      interleaved[o + 1] = positions[v + 1];
      interleaved[o + 2] = positions[v + 2];
      interleaved[o + 3] = normals[v];
      interleaved[o + 4] = normals[v + 1];
      interleaved[o + 5] = normals[v + 2];
    }
    const label = `${this.owner}:${mesh.model.name}#${mesh.id}:soup`;
    const vertices = new GpuBuffer(this.ctx, `${label}:vertices`, 'vertex', interleaved);
    const entry = { vertices, vertexArray: new VertexArray(this.ctx, `${label}:vao`, vertices, null), triangleCount: indices.length / 3 };
    this.entries.set(mesh, entry);
    return entry;
  }

  release(mesh: GpuMesh): void {
    const e = this.entries.get(mesh);
    if (!e) return;
    e.vertexArray.dispose();
    e.vertices.dispose();
    this.entries.delete(mesh);
  }

  get(mesh: GpuMesh): TriangleSoup {
    const e = this.entries.get(mesh);
    if (!e) throw new Error(`${this.owner}: mesh '${mesh.model.name}' was not prepared`);
    return e;
  }

  get byteLength(): number {
    let n = 0;
    for (const e of this.entries.values()) n += e.vertices.byteLength;
    return n;
  }

  dispose(): void {
    for (const e of this.entries.values()) {
      e.vertexArray.dispose();
      e.vertices.dispose();
    }
    this.entries.clear();
  }
}
