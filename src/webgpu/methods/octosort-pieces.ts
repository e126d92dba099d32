import type { Mesh } from '../../core/mesh';
import { splitPiecesGeometry, type SplitPieces } from '../../core/split/piece-clip';
import { interleavePieceVertices, PIECE_VERTEX_LAYOUT } from '../../core/split/piece-stream';
import { createBufferWith } from '../buffers';
import type { DrawUniforms } from '../draw-uniforms';
import { meshPipeline, specialise } from '../pipelines';
import shadeWgsl from '../shaders/shade.wgsl?raw';
import octantWgsl from '../shaders/octosort-octant.wgsl?raw';
import octosortWgsl from '../shaders/octosort.wgsl?raw';
import pieceWgsl from '../shaders/octosort-piece.wgsl?raw';
import pieceEdgeWgsl from '../shaders/piece-edge.wgsl?raw';

// WebGPU octosort's raster-neutral drawing of a split mesh (option raster=neutral), the twin
// of src/methods/piece-mesh.ts: the same piece vertex stream (core/split/piece-stream.ts) and
// orders over it (pieceMeshOrders), drawn with octosort-piece.wgsl. The pass plan and its
// draws are the method's own, unchanged: to them the pieces are triangles.

/** The vertex input layout of the piece stream (octosort-piece.wgsl's PieceVertexIn), one interleaved buffer. */
export const PIECE_VERTEX_BUFFERS: GPUVertexBufferLayout[] = [
  {
    arrayStride: PIECE_VERTEX_LAYOUT.floats * 4,
    attributes: [
      { shaderLocation: 0, offset: PIECE_VERTEX_LAYOUT.position * 4, format: 'float32x3' },
      { shaderLocation: 1, offset: PIECE_VERTEX_LAYOUT.normal * 4, format: 'float32x3' },
      { shaderLocation: 2, offset: PIECE_VERTEX_LAYOUT.edge0 * 4, format: 'float32x4' },
      { shaderLocation: 3, offset: PIECE_VERTEX_LAYOUT.edge1 * 4, format: 'float32x4' },
      { shaderLocation: 4, offset: PIECE_VERTEX_LAYOUT.edge2 * 4, format: 'float32x4' },
    ],
  },
];

/**
 * An octosort shader module: shade.wgsl, the octant functions and `body` (octosort.wgsl,
 * octosort-piece.wgsl or octosort-scene.wgsl), with the //#clip lines kept where `clip` (and
 * the lines of any other `flags`, as pipelines.ts `specialise`).
 */
export function octosortModule(device: GPUDevice, label: string, body: string, clip: boolean, flags: Record<string, boolean> = {}): GPUShaderModule {
  const code = specialise(`${shadeWgsl}\n${octantWgsl}\n${body}`, { ...flags, clip });
  // enable directives must come first in a module: shade.wgsl has none, so move it up.
  const ordered = code.includes('enable clip_distances;') ? `enable clip_distances;\n${code.replace('enable clip_distances;', '')}` : code;
  return device.createShaderModule({ label, code: ordered });
}

/** octosort.wgsl's module (the method's mesh drawing), for the method to build its pipeline from. */
export function octosortMeshModule(device: GPUDevice, clip: boolean): GPUShaderModule {
  return octosortModule(device, 'octosort', octosortWgsl, clip);
}

/**
 * The two piece pipelines: `clipped` for octant passes (clip distances where `clip`, the ray
 * test by the draw's uniforms) and `plain` for single-pass objects and outside orders (no clip
 * distances: its draws carry octant 0 and no ray test). Both apply the piece test: every draw
 * of a piece stream needs it.
 */
export function piecePipelines(device: GPUDevice, draws: DrawUniforms, format: GPUTextureFormat, clip: boolean): { clipped: GPURenderPipeline; plain: GPURenderPipeline } {
  const body = `${pieceEdgeWgsl}\n${pieceWgsl}`;
  const clipped = octosortModule(device, 'octosort:pieces', body, clip);
  const plain = clip ? octosortModule(device, 'octosort:pieces:plain', body, false) : clipped;
  return {
    clipped: meshPipeline(device, 'octosort:pieces', clipped, [draws.layout], format, undefined, undefined, PIECE_VERTEX_BUFFERS),
    plain: meshPipeline(device, 'octosort:pieces:plain', plain, [draws.layout], format, undefined, undefined, PIECE_VERTEX_BUFFERS),
  };
}

/**
 * The piece vertex stream of one split mesh on the device (PIECE_VERTEX_LAYOUT, 216 bytes per
 * piece), built by the same core code as WebGL2's (rasterNeutralGeometry,
 * interleavePieceVertices). No index buffer of its own: the method's orders index it.
 */
export class WebGpuPieceVertices {
  readonly buffer: GPUBuffer;

  constructor(device: GPUDevice, label: string, pieces: SplitPieces, split: Mesh) {
    const data = interleavePieceVertices(splitPiecesGeometry(pieces, split));
    this.buffer = createBufferWith(device, `${label}:pieces`, data, GPUBufferUsage.VERTEX);
  }

  get byteLength(): number {
    return this.buffer.size;
  }

  bind(pass: GPURenderPassEncoder): void {
    pass.setVertexBuffer(0, this.buffer);
  }

  destroy(): void {
    this.buffer.destroy();
  }
}
