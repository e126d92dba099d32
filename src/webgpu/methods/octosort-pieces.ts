import type { Mesh } from '../../core/mesh';
import type { OctosortOptions } from '../../core/octosort-options';
import type { WebGpuContext } from '../device';
import { splitPiecesGeometry, type SplitPieces } from '../../core/split/piece-clip';
import { pieceEdgeScales } from '../../core/split/piece-edge-scales';
import { interleavePieceVertices, PIECE_VERTEX_LAYOUT } from '../../core/split/piece-stream';
import { createBufferWith } from '../buffers';
import type { DrawUniforms } from '../draw-uniforms';
import { meshPipeline, specialise } from '../pipelines';
import shadeWgsl from '../shaders/shade.wgsl?raw';
import octantWgsl from '../shaders/octosort-octant.wgsl?raw';
import octosortWgsl from '../shaders/octosort.wgsl?raw';
import pieceWgsl from '../shaders/octosort-piece.wgsl?raw';
import pieceEdgeWgsl from '../shaders/piece-edge.wgsl?raw';
import pieceClipDistancesWgsl from '../shaders/piece-clip-distances.wgsl?raw';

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
 * octosort-piece.wgsl or octosort-scene.wgsl), with the //#clip lines kept where `clip` (the
 * octant's clip distances) and the lines of any other `flags`, as pipelines.ts `specialise`.
 * With `flags.pieceClip` (option pieceClip: piece-clip-distances.wgsl) the piece's three clip
 * distances follow the octant's: CLIP_DISTANCES and PIECE_CLIP_FIRST are prepended for the
 * //#clipOut lines (6 and 3 in a clipped pipeline, 3 and 0 in a plain one: WebGPU has no
 * per-draw enable, every declared distance clips).
 */
export function octosortModule(device: GPUDevice, label: string, body: string, clip: boolean, flags: Record<string, boolean> = {}): GPUShaderModule {
  const pieceClip = flags.pieceClip ?? false;
  const clipOut = clip || pieceClip;
  const counts = clipOut ? `const CLIP_DISTANCES: u32 = ${(clip ? 3 : 0) + (pieceClip ? 3 : 0)}u;\nconst PIECE_CLIP_FIRST: u32 = ${clip ? 3 : 0}u;\n` : '';
  const extra = pieceClip ? `${pieceClipDistancesWgsl}\n` : '';
  const code = specialise(`${counts}${shadeWgsl}\n${octantWgsl}\n${extra}${body}`, { ...flags, clip, clipOut });
  // enable directives must come first in a module: shade.wgsl has none, so move it up.
  const ordered = code.includes('enable clip_distances;') ? `enable clip_distances;\n${code.replace('enable clip_distances;', '')}` : code;
  return device.createShaderModule({ label, code: ordered });
}

/** octosort.wgsl's module (the method's mesh drawing), for the method to build its pipeline from. */
export function octosortMeshModule(device: GPUDevice, clip: boolean): GPUShaderModule {
  return octosortModule(device, 'octosort', octosortWgsl, clip);
}

/** The notice when option pieceClip cannot be honoured (both WebGPU octosort methods). */
export const PIECE_CLIP_FALLBACK = 'octosort (WebGPU): option pieceClip needs the clip-distances feature, which this device lacks: split meshes are drawn with the piece test alone (the same image, more fragments)';

/** Whether option pieceClip is wanted but the device cannot clip (no clip-distances; clip=discard is the caller's own choice). */
export function pieceClipMissing(options: OctosortOptions, ctx: WebGpuContext): boolean {
  return options.pieceClip && options.clip !== 'discard' && !ctx.caps.clipDistances;
}

/** pieceClip's second vertex buffer: per piece vertex its edge tests' gradient lengths (core pieceEdgeScales), 12 bytes. */
export function edgeScaleBuffer(shaderLocation: number): GPUVertexBufferLayout {
  return { arrayStride: 12, attributes: [{ shaderLocation, offset: 0, format: 'float32x3' }] };
}

/**
 * The two piece pipelines: `clipped` for octant passes (clip distances where `clip`, the ray
 * test by the draw's uniforms) and `plain` for single-pass objects and outside orders (no
 * octant clip distances: its draws carry octant 0 and no ray test). Both apply the piece test:
 * every draw of a piece stream needs it. With `pieceClip` (it needs `clip`, the feature) both
 * also clip each source to its piece plus the draw's band (the edge scales at location 5).
 */
export function piecePipelines(device: GPUDevice, draws: DrawUniforms, format: GPUTextureFormat, clip: boolean, pieceClip = false): { clipped: GPURenderPipeline; plain: GPURenderPipeline } {
  const body = `${pieceEdgeWgsl}\n${pieceWgsl}`;
  const flags = { pieceClip };
  const clipped = octosortModule(device, 'octosort:pieces', body, clip, flags);
  const plain = clip ? octosortModule(device, 'octosort:pieces:plain', body, false, flags) : clipped;
  const buffers = pieceClip ? [...PIECE_VERTEX_BUFFERS, edgeScaleBuffer(5)] : PIECE_VERTEX_BUFFERS;
  return {
    clipped: meshPipeline(device, 'octosort:pieces', clipped, [draws.layout], format, undefined, undefined, buffers),
    plain: meshPipeline(device, 'octosort:pieces:plain', plain, [draws.layout], format, undefined, undefined, buffers),
  };
}

/**
 * The piece vertex stream of one split mesh on the device (PIECE_VERTEX_LAYOUT, 216 bytes per
 * piece), built by the same core code as WebGL2's (rasterNeutralGeometry,
 * interleavePieceVertices), and with `pieceClip` the edge scales beside it (core
 * pieceEdgeScales, 36 bytes per piece, as WebGL2's PieceVertices). No index buffer of its own:
 * the method's orders index it.
 */
export class WebGpuPieceVertices {
  readonly buffer: GPUBuffer;
  /** Option pieceClip: the edge scales (vertex buffer 1), else null. */
  readonly edgeScales: GPUBuffer | null;

  constructor(device: GPUDevice, label: string, pieces: SplitPieces, split: Mesh, pieceClip = false) {
    const g = splitPiecesGeometry(pieces, split);
    this.buffer = createBufferWith(device, `${label}:pieces`, interleavePieceVertices(g), GPUBufferUsage.VERTEX);
    this.edgeScales = pieceClip ? createBufferWith(device, `${label}:edge-scales`, pieceEdgeScales(pieces.original, pieces.source, g.planes), GPUBufferUsage.VERTEX) : null;
  }

  get byteLength(): number {
    return this.buffer.size + (this.edgeScales?.size ?? 0);
  }

  bind(pass: GPURenderPassEncoder): void {
    pass.setVertexBuffer(0, this.buffer);
    if (this.edgeScales) pass.setVertexBuffer(1, this.edgeScales);
  }

  destroy(): void {
    this.buffer.destroy();
    this.edgeScales?.destroy();
  }
}
