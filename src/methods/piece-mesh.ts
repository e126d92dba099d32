import type { Mesh } from '../core/mesh';
import { buildMeshOrders, type MeshOrders } from '../core/mesh-orders';
import type { PreparedModel } from '../core/prepared-model';
import { pieceOrderInput, rasterNeutralGeometry } from '../core/split/piece-clip';
import type { GlContext, Restorable } from '../gl/context';
import { GpuBuffer } from '../gl/buffer';
import { ATTRIB } from '../gl/program';
import shadeGlsl from '../gl/shaders/shade.glsl?raw';
import shadeFragmentGlsl from '../gl/shaders/shade-fragment.glsl?raw';
import pieceVert from '../gl/shaders/octosort-piece.vert?raw';
import pieceFrag from '../gl/shaders/octosort-piece.frag?raw';
import { OCTOSORT_FRAGMENT_CHUNK, OCTOSORT_VERTEX_CHUNK } from '../webgl/chunks';
import { interleavePieceVertices, OCTOSORT_PIECE_FRAGMENT_CHUNK, OCTOSORT_PIECE_VERTEX_CHUNK, PIECE_VERTEX_LAYOUT } from '../webgl/pieces';

// Method octosort's raster-neutral drawing of a split mesh (option raster=neutral), as a user
// of octosort/webgl's piece chunks: its own vertex stream (each piece as its source triangle)
// and orders over that stream. The drawer (OctosortDrawer) is the same as for any mesh.

/** The octosort program with the piece test, from the same chunks an app includes. */
export function pieceProgramSource(vertexPrelude: string): { vertex: string; fragment: string } {
  return {
    vertex: `${vertexPrelude}\n${shadeGlsl}\n${OCTOSORT_VERTEX_CHUNK}\n${OCTOSORT_PIECE_VERTEX_CHUNK}\n${pieceVert}`,
    fragment: `${shadeFragmentGlsl}\nprecision highp int;\n${OCTOSORT_FRAGMENT_CHUNK}\n${OCTOSORT_PIECE_FRAGMENT_CHUNK}\n${pieceFrag}`,
  };
}

/** The split a model carries, or null where it has none (drawn as it is). */
export function piecesOf(model: PreparedModel): PreparedModel['pieces'] | null {
  const p = model.pieces;
  if (!p || p.source.length * 3 !== model.mesh.indices.length) return null;
  return p;
}

/**
 * The orders of a raster-neutral draw: built from the split mesh unwelded (pieceOrderInput),
 * so index 3t + k is corner k of piece t, which is the piece vertex stream's numbering.
 * `outside` builds the 18 outside orders too.
 */
export function pieceMeshOrders(split: Mesh, outside: boolean, keys: 'key' | 'repaired' = 'key'): { orders: MeshOrders; soup: Mesh } {
  const input = pieceOrderInput(split);
  const soup: Mesh = { positions: input.positions, normals: new Float32Array(0), indices: input.indices, bounds: input.bounds };
  // The library's own builder (rank tables: the drawer gathers the index data at upload).
  const orders = buildMeshOrders(soup, { outside: outside ? 'all' : 'off', orders: keys });
  return { orders, soup };
}

/**
 * The piece vertex stream on the GPU (PIECE_VERTEX_LAYOUT) and a vertex array over it, with
 * position and normal at the shared locations and the edge tests at 2-4. No index buffer of
 * its own: the drawer binds its orders while it draws.
 */
export class PieceVertices implements Restorable {
  readonly vertices: GpuBuffer;
  private vao: WebGLVertexArrayObject | null = null;
  readonly byteLength = 0;

  constructor(private readonly ctx: GlContext, readonly label: string, original: Mesh, split: Mesh, source: Uint32Array, reference?: Float64Array) {
    this.vertices = new GpuBuffer(ctx, `${label}:vertices`, 'vertex', interleavePieceVertices(rasterNeutralGeometry(original, split, source, reference)));
    this.restore();
    ctx.track(this);
  }

  restore(): void {
    const gl = this.ctx.gl;
    const vao = gl.createVertexArray();
    if (!vao) {
      if (gl.isContextLost()) return;
      throw new Error(`${this.label}: createVertexArray failed`);
    }
    this.vao = vao;
    const L = PIECE_VERTEX_LAYOUT, stride = L.floats * 4;
    gl.bindVertexArray(vao);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.vertices.buffer);
    const attrib = (loc: number, size: number, at: number) => {
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, size, gl.FLOAT, false, stride, at * 4);
    };
    attrib(ATTRIB.position, 3, L.position);
    attrib(ATTRIB.normal, 3, L.normal);
    attrib(2, 4, L.edge0);
    attrib(3, 4, L.edge1);
    attrib(4, 4, L.edge2);
    gl.bindVertexArray(null);
    gl.bindBuffer(gl.ARRAY_BUFFER, null);
  }

  bind(): void {
    this.ctx.gl.bindVertexArray(this.vao);
  }

  dispose(): void {
    if (this.vao) this.ctx.gl.deleteVertexArray(this.vao);
    this.vao = null;
    this.vertices.dispose();
    this.ctx.untrack(this);
  }
}
