import type { Mesh } from '../core/mesh';
import { splitPiecesGeometry, type SplitPieces } from '../core/split/piece-clip';
import { pieceEdgeScales } from '../core/split/piece-edge-scales';
import { interleavePieceVertices, pieceMeshOrders, piecesOf, PIECE_VERTEX_LAYOUT } from '../core/split/piece-stream';
import type { GlContext, Restorable } from '../gl/context';
import { GpuBuffer } from '../gl/buffer';
import { ATTRIB } from '../gl/program';
import shadeGlsl from '../gl/shaders/shade.glsl?raw';
import shadeFragmentGlsl from '../gl/shaders/shade-fragment.glsl?raw';
import pieceVert from '../gl/shaders/octosort-piece.vert?raw';
import pieceClipDistancesGlsl from '../gl/shaders/piece-clip-distances.glsl?raw';
import pieceFrag from '../gl/shaders/octosort-piece.frag?raw';
import { OCTOSORT_FRAGMENT_CHUNK, OCTOSORT_VERTEX_CHUNK } from '../webgl/chunks';
import { OCTOSORT_PIECE_FRAGMENT_CHUNK, OCTOSORT_PIECE_VERTEX_CHUNK } from '../webgl/pieces';

// Method octosort's raster-neutral drawing of a split mesh (option raster=neutral), as a user
// of octosort/webgl's piece chunks: its own vertex stream (each piece as its source triangle)
// and orders over that stream. The drawer (OctosortDrawer) is the same as for any mesh.

/** The octosort program with the piece test, from the same chunks an app includes. */
export function pieceProgramSource(vertexPrelude: string): { vertex: string; fragment: string } {
  return {
    vertex: `${vertexPrelude}\n${shadeGlsl}\n${OCTOSORT_VERTEX_CHUNK}\n${OCTOSORT_PIECE_VERTEX_CHUNK}\n${pieceClipDistancesGlsl}\n${pieceVert}`,
    fragment: `${shadeFragmentGlsl}\nprecision highp int;\n${OCTOSORT_FRAGMENT_CHUNK}\n${OCTOSORT_PIECE_FRAGMENT_CHUNK}\n${pieceFrag}`,
  };
}

export { pieceMeshOrders, piecesOf };

/**
 * The piece vertex stream on the GPU (PIECE_VERTEX_LAYOUT) and a vertex array over it, with
 * position and normal at the shared locations and the edge tests at 2-4. No index buffer of
 * its own: the drawer binds its orders while it draws.
 */
export class PieceVertices implements Restorable {
  readonly vertices: GpuBuffer;
  private vao: WebGLVertexArrayObject | null = null;
  readonly byteLength = 0;

  /** Per vertex, each piece edge's model-space gradient length (option pieceClip), or null. */
  readonly edgeScales: GpuBuffer | null;

  /** `pieces` as the split carries them (reference coordinates) or a baked file (stored edge tests): splitPiecesGeometry. */
  constructor(private readonly ctx: GlContext, readonly label: string, pieces: SplitPieces, split: Mesh, clip = false) {
    const g = splitPiecesGeometry(pieces, split);
    this.vertices = new GpuBuffer(ctx, `${label}:vertices`, 'vertex', interleavePieceVertices(g));
    this.edgeScales = clip ? new GpuBuffer(ctx, `${label}:edge-scales`, 'vertex', pieceEdgeScales(pieces.original, pieces.source, g.planes)) : null;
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
    if (this.edgeScales) {
      gl.bindBuffer(gl.ARRAY_BUFFER, this.edgeScales.buffer);
      gl.enableVertexAttribArray(5);
      gl.vertexAttribPointer(5, 3, gl.FLOAT, false, 12, 0);
    }
    gl.bindVertexArray(null);
    gl.bindBuffer(gl.ARRAY_BUFFER, null);
  }

  get clips(): boolean {
    return this.edgeScales !== null;
  }

  bind(): void {
    this.ctx.gl.bindVertexArray(this.vao);
  }

  dispose(): void {
    if (this.vao) this.ctx.gl.deleteVertexArray(this.vao);
    this.vao = null;
    this.vertices.dispose();
    this.edgeScales?.dispose();
    this.ctx.untrack(this);
  }
}
