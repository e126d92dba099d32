import { emptyCounters, type FrameCounters } from '../../core/counters';
import { ObjectMatrices } from '../../core/object-matrices';
import { readBuffer } from '../buffers';
import type { WebGpuContext } from '../device';
import { DrawUniforms } from '../draw-uniforms';
import type { WebGpuMesh } from '../mesh';
import { PREMULTIPLIED_OVER } from '../pipelines';
import shadeWgsl from '../shaders/shade.wgsl?raw';
import buildWgsl from '../shaders/abuffer-build.wgsl?raw';
import resolveWgsl from '../shaders/abuffer-resolve.wgsl?raw';
import type { Frame, MethodOptions, WebGpuMethod, WebGpuMethodDescriptor, WebGpuObject, WebGpuTarget } from '../types';
import { targetFormat } from './none';

/** Bytes per A-buffer node (abuffer-build.wgsl: colour as 4 halves, depth, triangle, next). */
export const NODE_BYTES = 20;
/** Fragments sorted per pixel at most (abuffer-resolve.wgsl), peel's default layer cap. */
export const ABUFFER_MAX_LAYERS = 128;

export interface ABufferOptions {
  /** Node capacity to start with (grown on overflow, kept for later frames); 0: 4 per pixel. */
  initialNodes: number;
  /**
   * Most bytes the node buffer may take; 0: the device's limit (maxStorageBufferBindingSize
   * and maxBufferSize). A frame needing more is rendered in horizontal tiles.
   */
  budgetBytes: number;
}

export function parseABufferOptions(o: MethodOptions): ABufferOptions {
  const int = (k: string) => {
    const v = o[k] === undefined ? 0 : Number(o[k]);
    if (!Number.isInteger(v) || v < 0) throw new Error(`abuffer: option ${k}=${o[k]} is not an integer >= 0`);
    return v;
  };
  const initialNodes = int('initialNodes');
  const budgetBytes = int('budgetBytes');
  if (budgetBytes && budgetBytes < NODE_BYTES) throw new Error(`abuffer: option budgetBytes=${budgetBytes} holds no node (${NODE_BYTES} bytes)`);
  return { initialNodes, budgetBytes };
}

interface Tile {
  y0: number;
  rows: number;
}

/**
 * WebGPU method `abuffer`: per-pixel linked lists (Yang et al. 2010), an exact per-fragment
 * ground truth that does not peel, independent of `peel`'s depth-test machinery.
 *
 * Per tile of rows (the whole frame unless memory forces tiles):
 *  1. build: clear the heads and the node counter; draw every object (vertex pulling,
 *     abuffer-build.wgsl), each fragment appended to its pixel's list; then read the counter
 *     back. Nothing is blended yet.
 *  2. If the counter exceeds the capacity, fragments were dropped: the capacity grows to
 *     the next power of two holding them and the tile is built again; if that would exceed
 *     the budget (maxStorageBufferBindingSize, or the option), the tile is split in two and
 *     each half built on its own. No fragment is ever dropped from an image: only a complete
 *     list is resolved.
 *  3. resolve (abuffer-resolve.wgsl): sort each pixel's list, composite, blend over.
 * The counter readback makes every build a GPU round trip: fine for a ground truth, and the
 * capacity is kept, so a steady view builds each tile once.
 *
 * Memory: heads 4 bytes per pixel of the tallest tile, nodes NODE_BYTES each (capacity).
 * Counters: passes = builds (tiles and retries), drawCalls = objects per build + one resolve
 * per tile, triangles = what the builds submitted; extra = { layers (most fragments on a
 * pixel), fragments, tiles, retries, nodeBytes, headBytes, capped (pixels over
 * ABUFFER_MAX_LAYERS, whose farthest fragments were left out: reported, as peel's `capped`) }.
 */
export class WebGpuABufferMethod implements WebGpuMethod {
  readonly id = 'abuffer';
  private readonly draws: DrawUniforms;
  private readonly matrices = new ObjectMatrices();
  private readonly build: GPURenderPipeline;
  private readonly resolve: GPURenderPipeline;
  private readonly abLayout: GPUBindGroupLayout;
  private readonly meshLayout: GPUBindGroupLayout;
  private readonly resolveLayout: GPUBindGroupLayout;
  private readonly params: GPUBuffer;
  private readonly counter: GPUBuffer;
  private readonly stats: GPUBuffer;
  private heads: GPUBuffer | null = null;
  private nodes: GPUBuffer | null = null;
  private capacity = 0;
  private readonly meshGroups = new Map<WebGpuMesh, GPUBindGroup>();
  private readonly options: ABufferOptions;

  constructor(private readonly ctx: WebGpuContext, options: MethodOptions = {}) {
    this.options = parseABufferOptions(options);
    const device = ctx.device;
    const format = targetFormat(options);
    this.draws = new DrawUniforms(device, 'abuffer');
    const storage = (binding: number, type: GPUBufferBindingType, visibility: GPUShaderStageFlags = GPUShaderStage.FRAGMENT): GPUBindGroupLayoutEntry => ({ binding, visibility, buffer: { type } });
    this.abLayout = device.createBindGroupLayout({
      label: 'abuffer:build',
      entries: [{ binding: 0, visibility: GPUShaderStage.FRAGMENT, buffer: { type: 'uniform' } }, storage(1, 'storage'), storage(2, 'storage'), storage(3, 'storage')],
    });
    this.meshLayout = device.createBindGroupLayout({
      label: 'abuffer:mesh',
      entries: [0, 1, 2].map((b) => storage(b, 'read-only-storage', GPUShaderStage.VERTEX)),
    });
    this.resolveLayout = device.createBindGroupLayout({
      label: 'abuffer:resolve',
      entries: [{ binding: 0, visibility: GPUShaderStage.FRAGMENT, buffer: { type: 'uniform' } }, storage(1, 'read-only-storage'), storage(2, 'read-only-storage'), storage(3, 'storage')],
    });
    const buildModule = device.createShaderModule({ label: 'abuffer:build', code: `${shadeWgsl}\n${buildWgsl}` });
    this.build = device.createRenderPipeline({
      label: 'abuffer:build',
      layout: device.createPipelineLayout({ bindGroupLayouts: [this.draws.layout, this.abLayout, this.meshLayout] }),
      vertex: { module: buildModule, entryPoint: 'vs_main' },
      fragment: { module: buildModule, entryPoint: 'fs_main', targets: [{ format, writeMask: 0 }] },
      primitive: { topology: 'triangle-list', cullMode: 'none' },
    });
    const resolveModule = device.createShaderModule({ label: 'abuffer:resolve', code: resolveWgsl });
    this.resolve = device.createRenderPipeline({
      label: 'abuffer:resolve',
      layout: device.createPipelineLayout({ bindGroupLayouts: [this.resolveLayout] }),
      vertex: { module: resolveModule, entryPoint: 'vs_main' },
      fragment: { module: resolveModule, entryPoint: 'fs_main', targets: [{ format, blend: PREMULTIPLIED_OVER }] },
      primitive: { topology: 'triangle-list' },
    });
    this.params = device.createBuffer({ label: 'abuffer:params', size: 16, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST });
    this.counter = device.createBuffer({ label: 'abuffer:counter', size: 4, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST });
    this.stats = device.createBuffer({ label: 'abuffer:stats', size: 8, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST });
  }

  get byteLength(): number {
    return this.draws.byteLength + (this.heads?.size ?? 0) + (this.nodes?.size ?? 0) + 28;
  }

  /** Bytes the node buffer may take: the option, the device's binding and buffer limits. */
  get budgetBytes(): number {
    const caps = this.ctx.caps;
    const device = Math.min(caps.maxStorageBufferBindingSize, caps.maxBufferSize);
    return this.options.budgetBytes ? Math.min(this.options.budgetBytes, device) : device;
  }

  prepare(mesh: WebGpuMesh): void {
    if (this.meshGroups.has(mesh)) return;
    this.meshGroups.set(
      mesh,
      this.ctx.device.createBindGroup({
        label: `abuffer:${mesh.model.name}`,
        layout: this.meshLayout,
        entries: [mesh.positions, mesh.normals, mesh.indices].map((buffer, binding) => ({ binding, resource: { buffer } })),
      }),
    );
  }

  release(mesh: WebGpuMesh): void {
    this.meshGroups.delete(mesh);
  }

  async render(frame: Frame, objects: readonly WebGpuObject[], target: WebGpuTarget): Promise<FrameCounters> {
    const device = this.ctx.device;
    const counters = emptyCounters();
    const { width, height } = target;
    const maxNodes = Math.floor(this.budgetBytes / NODE_BYTES);
    if (this.capacity === 0) this.capacity = Math.min(maxNodes, this.options.initialNodes || width * height * 4);
    this.draws.begin();
    let base = 0;
    const offsets = objects.map((o) => {
      const offset = this.draws.push(frame, this.matrices.updateFor(frame, o), target, { triangleBase: base });
      base += o.mesh.triangleCount;
      return offset;
    });
    const drawGroup = this.draws.upload();
    device.queue.writeBuffer(this.stats, 0, new Uint32Array(2));
    let tiles = 0, retries = 0, fragments = 0;
    const pending: Tile[] = [{ y0: 0, rows: height }];
    while (pending.length) {
      const tile = pending.shift()!;
      const needed = await this.buildTile(tile, target, objects, offsets, drawGroup, counters);
      if (needed <= this.capacity) {
        this.resolveTile(tile, width, target, counters);
        tiles++;
        fragments += needed;
        continue;
      }
      retries++;
      if (needed <= maxNodes) {
        let c = this.capacity;
        while (c < needed) c *= 2;
        this.capacity = Math.min(c, maxNodes);
        pending.unshift(tile);
      } else if (tile.rows > 1) {
        // Split in two; the halves are built before the tiles after them, top to bottom.
        const top = Math.ceil(tile.rows / 2);
        this.capacity = maxNodes;
        pending.unshift({ y0: tile.y0, rows: top }, { y0: tile.y0 + top, rows: tile.rows - top });
      } else {
        throw new Error(`abuffer: one row of ${width} pixels holds ${needed} fragments, more than the node budget of ${maxNodes} (${this.budgetBytes} bytes)`);
      }
    }
    const [layers, capped] = new Uint32Array(await readBuffer(device, this.stats, 8));
    counters.extra = { layers, fragments, tiles, retries, nodeBytes: this.nodes?.size ?? 0, headBytes: this.heads?.size ?? 0, capped };
    return counters;
  }

  /** Builds one tile's lists; returns the fragment count (the counter), which may exceed the capacity. */
  private async buildTile(tile: Tile, target: WebGpuTarget, objects: readonly WebGpuObject[], offsets: number[], drawGroup: GPUBindGroup, counters: FrameCounters): Promise<number> {
    const device = this.ctx.device;
    const width = target.width;
    this.ensureBuffers(width * tile.rows);
    device.queue.writeBuffer(this.params, 0, new Uint32Array([width, tile.y0, tile.rows, this.capacity]));
    const encoder = device.createCommandEncoder({ label: 'abuffer:build' });
    encoder.clearBuffer(this.heads!, 0, width * tile.rows * 4);
    encoder.clearBuffer(this.counter);
    const abGroup = device.createBindGroup({
      layout: this.abLayout,
      entries: [
        { binding: 0, resource: { buffer: this.params } },
        { binding: 1, resource: { buffer: this.counter } },
        { binding: 2, resource: { buffer: this.heads!, size: width * tile.rows * 4 } },
        { binding: 3, resource: { buffer: this.nodes! } },
      ],
    });
    // The target is the colour attachment only because a render pass needs one: write mask 0.
    const pass = encoder.beginRenderPass({ label: 'abuffer:build', colorAttachments: [{ view: target.view, loadOp: 'load', storeOp: 'store' }] });
    pass.setPipeline(this.build);
    pass.setScissorRect(0, tile.y0, width, tile.rows);
    pass.setBindGroup(1, abGroup);
    objects.forEach((o, i) => {
      const group = this.meshGroups.get(o.mesh);
      if (!group) throw new Error(`abuffer: mesh ${o.mesh.model.name} was not prepared`);
      pass.setBindGroup(0, drawGroup, [offsets[i]]);
      pass.setBindGroup(2, group);
      pass.draw(o.mesh.triangleCount * 3);
      counters.drawCalls++;
      counters.triangles += o.mesh.triangleCount;
    });
    pass.end();
    device.queue.submit([encoder.finish()]);
    counters.passes++;
    return new Uint32Array(await readBuffer(device, this.counter, 4))[0];
  }

  private resolveTile(tile: Tile, width: number, target: WebGpuTarget, counters: FrameCounters): void {
    const device = this.ctx.device;
    const group = device.createBindGroup({
      layout: this.resolveLayout,
      entries: [
        { binding: 0, resource: { buffer: this.params } },
        { binding: 1, resource: { buffer: this.heads!, size: width * tile.rows * 4 } },
        { binding: 2, resource: { buffer: this.nodes! } },
        { binding: 3, resource: { buffer: this.stats } },
      ],
    });
    const encoder = device.createCommandEncoder({ label: 'abuffer:resolve' });
    const pass = encoder.beginRenderPass({ label: 'abuffer:resolve', colorAttachments: [{ view: target.view, loadOp: 'load', storeOp: 'store' }] });
    pass.setPipeline(this.resolve);
    pass.setScissorRect(0, tile.y0, width, tile.rows);
    pass.setBindGroup(0, group);
    pass.draw(3);
    pass.end();
    device.queue.submit([encoder.finish()]);
    counters.drawCalls++;
  }

  private ensureBuffers(pixels: number): void {
    const device = this.ctx.device;
    if (!this.heads || this.heads.size < pixels * 4) {
      this.heads?.destroy();
      this.heads = device.createBuffer({ label: 'abuffer:heads', size: pixels * 4, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST });
    }
    const nodeBytes = Math.max(NODE_BYTES, this.capacity * NODE_BYTES);
    if (!this.nodes || this.nodes.size < nodeBytes) {
      this.nodes?.destroy();
      this.nodes = device.createBuffer({ label: 'abuffer:nodes', size: Math.ceil(nodeBytes / 4) * 4, usage: GPUBufferUsage.STORAGE });
    }
  }

  destroy(): void {
    this.heads?.destroy();
    this.nodes?.destroy();
    this.params.destroy();
    this.counter.destroy();
    this.stats.destroy();
    this.draws.destroy();
    this.meshGroups.clear();
    this.heads = this.nodes = null;
  }
}

export const webGpuABufferMethod: WebGpuMethodDescriptor = {
  id: 'abuffer',
  label: 'A-buffer (per-pixel linked lists), WebGPU',
  description: 'Every fragment into a per-pixel list, sorted and composited per pixel: an exact ground truth that does not peel.',
  create: (ctx, options) => new WebGpuABufferMethod(ctx, options),
};
