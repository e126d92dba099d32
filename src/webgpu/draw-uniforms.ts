import type { ObjectMatrices } from '../core/object-matrices';
import type { Frame } from '../methods/types';
import type { WebGpuTarget } from './types';

/** Bytes between two Draw records: the minimum uniform-buffer dynamic offset alignment. */
export const DRAW_STRIDE = 256;
const SHADING_CODE = { lit: 0, position: 1, count: 2 } as const;

export interface DrawExtras {
  windowToRay?: Float32Array;
  clipMarginPerW?: number;
  rayTest?: boolean;
  triangleBase?: number;
  /** Option pieceClip: the piece band in model units per clip w (windowToRayMatrix of pieceClipMarginPx); 0 by default. */
  pieceMarginPerW?: number;
  /** Count shading without the piece test (countKeepsPieceTest off: every rasterised fragment counted). */
  skipPieceTest?: boolean;
}

/**
 * The per-draw uniform records of one render call (shade.wgsl's Draw, layout documented
 * there), staged on the CPU and written with one writeBuffer. The buffer grows to the
 * largest frame seen; the bind group is rebuilt when it does. Group 0, binding 0, one
 * dynamic offset: `push` returns the offset of the record it wrote.
 */
export class DrawUniforms {
  readonly layout: GPUBindGroupLayout;
  private buffer: GPUBuffer | null = null;
  private group: GPUBindGroup | null = null;
  private staging = new ArrayBuffer(DRAW_STRIDE * 16);
  private f32 = new Float32Array(this.staging);
  private u32 = new Uint32Array(this.staging);
  private count = 0;

  constructor(private readonly device: GPUDevice, label: string) {
    this.layout = device.createBindGroupLayout({
      label: `${label}:draw-layout`,
      entries: [{ binding: 0, visibility: GPUShaderStage.VERTEX | GPUShaderStage.FRAGMENT, buffer: { type: 'uniform', hasDynamicOffset: true, minBindingSize: 224 } }],
    });
  }

  begin(): void {
    this.count = 0;
  }

  /** Writes one record for a draw into `target` (its height and row orientation). */
  push(frame: Frame, m: ObjectMatrices, target: WebGpuTarget, extras: DrawExtras = {}): number {
    const offset = this.count * DRAW_STRIDE;
    if (offset + DRAW_STRIDE > this.staging.byteLength) {
      const grown = new ArrayBuffer(this.staging.byteLength * 2);
      new Uint8Array(grown).set(new Uint8Array(this.staging));
      this.staging = grown;
      this.f32 = new Float32Array(grown);
      this.u32 = new Uint32Array(grown);
    }
    const f = this.f32, u = this.u32, b = offset / 4;
    f.set(m.modelView, b);
    f.set(frame.projection, b + 16);
    const r = extras.windowToRay;
    for (let c = 0; c < 3; c++) for (let k = 0; k < 3; k++) f[b + 32 + c * 4 + k] = r ? r[c * 3 + k] : 0;
    f[b + 44] = m.cameraModel[0];
    f[b + 45] = m.cameraModel[1];
    f[b + 46] = m.cameraModel[2];
    f[b + 47] = extras.clipMarginPerW ?? 0;
    f[b + 48] = frame.alpha;
    u[b + 49] = SHADING_CODE[frame.shading];
    u[b + 50] = extras.rayTest ? 1 : 0;
    const bottomUp = target.rowsBottomUp ?? true;
    f[b + 51] = bottomUp ? 0 : target.height;
    u[b + 52] = extras.triangleBase ?? 0;
    f[b + 53] = bottomUp ? 1 : -1;
    f[b + 54] = extras.pieceMarginPerW ?? 0;
    u[b + 55] = extras.skipPieceTest ? 1 : 0;
    this.count++;
    return offset;
  }

  /** Writes the staged records and returns the bind group to use with their offsets. */
  upload(): GPUBindGroup {
    const bytes = Math.max(1, this.count) * DRAW_STRIDE;
    if (!this.buffer || this.buffer.size < bytes) {
      this.buffer?.destroy();
      let size = DRAW_STRIDE * 16;
      while (size < bytes) size *= 2;
      this.buffer = this.device.createBuffer({ label: 'draw-uniforms', size, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST });
      this.group = this.device.createBindGroup({ layout: this.layout, entries: [{ binding: 0, resource: { buffer: this.buffer, size: 224 } }] });
    }
    this.device.queue.writeBuffer(this.buffer, 0, this.staging, 0, bytes);
    return this.group!;
  }

  get byteLength(): number {
    return this.buffer?.size ?? 0;
  }

  destroy(): void {
    this.buffer?.destroy();
    this.buffer = null;
    this.group = null;
  }
}
