import { emptyCounters, type FrameCounters } from '../../core/counters';
import { ObjectMatrices } from '../../core/object-matrices';
import { readBuffer } from '../buffers';
import type { WebGpuContext } from '../device';
import { DrawUniforms } from '../draw-uniforms';
import type { WebGpuMesh } from '../mesh';
import { overTarget } from '../pipelines';
import { RadixSorter } from '../radix-sort';
import keysWgsl from '../shaders/gpusort-keys.wgsl?raw';
import writeWgsl from '../shaders/gpusort-write.wgsl?raw';
import objectKeysWgsl from '../shaders/gpusort-object-keys.wgsl?raw';
import { GrowableBuffer } from '../buffers';
import type { Frame, MethodOptions, WebGpuMethod, WebGpuMethodDescriptor, WebGpuObject, WebGpuTarget } from '../types';
import { plainPipeline, targetFormat } from './none';

const PARAM_STRIDE = 256;

interface SortedMesh {
  keys: GPUBuffer;
  values: GPUBuffer;
  sorted: GPUBuffer;
  writeParams: GPUBuffer;
  write: GPUBindGroup;
}

/** Workgroups for one thread per item, 256 per group, folded into y past 65535 groups. */
function groupsFor(n: number): [number, number] {
  const g = Math.ceil(n / 256);
  return g <= 65535 ? [Math.max(1, g), 1] : [65535, Math.ceil(g / 65535)];
}

/**
 * WebGPU method `gpusort`: the strongest per-frame competitor, a per-frame triangle sort on
 * the GPU. Per object, in draw order, one compute pass (keys: squared centroid distance as
 * `sort`, gpusort-keys.wgsl; the project's LSD radix sort, radix-sort.ts; the sorted index
 * buffer, gpusort-write.wgsl) and one render pass drawing it plainly, one drawIndexed.
 * Objects are encoded one after the other, so a mesh placed twice reuses its buffers safely.
 *
 * Option `batch` (on): one sort for all objects of the call instead of one per object. The
 * keys of every object go into one array (ids base_i + t), are sorted by distance, then
 * stably by object (gpusort-object-keys.wgsl: one more 4-bit pass for up to 16 objects), so
 * each object's triangles end up contiguous and farthest first; each object's sorted
 * indices are written to its range of one index buffer and drawn from there. The order is
 * per object, the same as without batching; only the dispatch count changes (8 + 1 digit
 * passes over all triangles instead of 8 per object).
 *
 * Memory per mesh: keys and values 8 bytes per triangle, the sorted indices 12, plus the
 * sorter's scratch (8 per triangle of the largest mesh).
 * Option `timing` (with timestamp-query): the compute passes' GPU time is read back every
 * frame and reported as extra.sortMs (a round trip per frame: for measuring only).
 */
export class WebGpuSortMethod implements WebGpuMethod {
  readonly id = 'gpusort';
  private readonly draws: DrawUniforms;
  private readonly plain: GPURenderPipeline;
  private readonly keysPipeline: GPUComputePipeline;
  private readonly writePipeline: GPUComputePipeline;
  private readonly sorter: RadixSorter;
  private readonly matrices = new ObjectMatrices();
  private readonly meshes = new Map<WebGpuMesh, SortedMesh>();
  private keyParams: GPUBuffer | null = null;
  private readonly timing: boolean;
  private readonly batch: boolean;
  private readonly objectKeysPipeline: GPUComputePipeline;
  private readonly batchKeys: GrowableBuffer;
  private readonly batchValues: GrowableBuffer;
  private readonly batchSorted: GrowableBuffer;
  private readonly batchFirstIds: GrowableBuffer;
  private readonly batchParams: GrowableBuffer;
  private querySet: GPUQuerySet | null = null;
  private queryBuffer: GPUBuffer | null = null;

  constructor(private readonly ctx: WebGpuContext, options: MethodOptions = {}) {
    const device = ctx.device;
    const flag = (v: unknown) => v === true || v === 'on' || v === 'true';
    this.timing = flag(options.timing);
    this.batch = flag(options.batch);
    if (this.timing && !ctx.caps.timestampQuery) throw new Error('gpusort (WebGPU): timing=on needs the timestamp-query feature');
    this.draws = new DrawUniforms(device, 'gpusort');
    this.plain = plainPipeline(device, this.draws, 'gpusort', targetFormat(options));
    const compute = (label: string, code: string) => device.createComputePipeline({ label, layout: 'auto', compute: { module: device.createShaderModule({ label, code }), entryPoint: 'main' } });
    this.keysPipeline = compute('gpusort:keys', keysWgsl);
    this.writePipeline = compute('gpusort:write', writeWgsl);
    this.objectKeysPipeline = compute('gpusort:object-keys', objectKeysWgsl);
    const storage = GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST;
    this.batchKeys = new GrowableBuffer(device, 'gpusort:batch-keys', storage);
    this.batchValues = new GrowableBuffer(device, 'gpusort:batch-values', storage);
    this.batchSorted = new GrowableBuffer(device, 'gpusort:batch-sorted', GPUBufferUsage.STORAGE | GPUBufferUsage.INDEX);
    this.batchFirstIds = new GrowableBuffer(device, 'gpusort:batch-first-ids', GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST);
    this.batchParams = new GrowableBuffer(device, 'gpusort:batch-params', GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST);
    this.sorter = new RadixSorter(device);
  }

  get byteLength(): number {
    let n = this.draws.byteLength + this.sorter.byteLength + (this.keyParams?.size ?? 0);
    for (const b of [this.batchKeys, this.batchValues, this.batchSorted, this.batchFirstIds, this.batchParams]) n += b.byteLength;
    for (const m of this.meshes.values()) n += m.keys.size + m.values.size + m.sorted.size + m.writeParams.size;
    return n;
  }

  prepare(mesh: WebGpuMesh): void {
    if (this.meshes.has(mesh)) return;
    const device = this.ctx.device;
    const T = mesh.triangleCount;
    const label = `gpusort:${mesh.model.name}#${mesh.id}`;
    const usage = GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST;
    const keys = device.createBuffer({ label: `${label}:keys`, size: Math.max(4, T * 4), usage });
    const values = device.createBuffer({ label: `${label}:values`, size: Math.max(4, T * 4), usage });
    const sorted = device.createBuffer({ label: `${label}:sorted`, size: Math.max(4, T * 12), usage: GPUBufferUsage.STORAGE | GPUBufferUsage.INDEX });
    const writeParams = device.createBuffer({ label: `${label}:write-params`, size: 16, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST });
    device.queue.writeBuffer(writeParams, 0, new Uint32Array([T, 0, 0, 0])); // base 0: its own arrays
    const write = device.createBindGroup({
      layout: this.writePipeline.getBindGroupLayout(0),
      entries: [
        { binding: 0, resource: { buffer: writeParams } },
        { binding: 1, resource: { buffer: mesh.indices } },
        { binding: 2, resource: { buffer: values } },
        { binding: 3, resource: { buffer: sorted } },
      ],
    });
    this.meshes.set(mesh, { keys, values, sorted, writeParams, write });
  }

  release(mesh: WebGpuMesh): void {
    const m = this.meshes.get(mesh);
    if (!m) return;
    this.sorter.forget(m.keys);
    for (const b of [m.keys, m.values, m.sorted, m.writeParams]) b.destroy();
    this.meshes.delete(mesh);
  }

  async render(frame: Frame, objects: readonly WebGpuObject[], target: WebGpuTarget): Promise<FrameCounters> {
    const device = this.ctx.device;
    const counters = emptyCounters();
    // Per object: its Draw record and its key parameters (camera, triangle count) at a 256-byte stride.
    this.draws.begin();
    const params = new ArrayBuffer(Math.max(1, objects.length) * PARAM_STRIDE);
    const offsets = objects.map((o, i) => {
      const u = this.matrices.updateFor(frame, o);
      new Float32Array(params, i * PARAM_STRIDE, 3).set(u.cameraModel);
      new Uint32Array(params, i * PARAM_STRIDE + 12, 2).set([o.mesh.triangleCount, 0]);
      return this.draws.push(frame, u, target);
    });
    const group = this.draws.upload();
    if (this.batch) return this.renderBatch(frame, objects, target, group, offsets, counters);
    if (!this.keyParams || this.keyParams.size < params.byteLength) {
      this.keyParams?.destroy();
      this.keyParams = device.createBuffer({ label: 'gpusort:key-params', size: params.byteLength * 2, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST });
    }
    device.queue.writeBuffer(this.keyParams, 0, params);
    this.sorter.reserve(objects.reduce((n, o) => Math.max(n, o.mesh.triangleCount), 0));
    const timestamps = this.timing ? this.timestamps(objects.length) : null;
    const encoder = device.createCommandEncoder({ label: 'gpusort' });
    objects.forEach((o, i) => {
      const m = this.meshes.get(o.mesh);
      if (!m) throw new Error(`gpusort (WebGPU): mesh ${o.mesh.model.name} was not prepared`);
      const T = o.mesh.triangleCount;
      const keysGroup = device.createBindGroup({
        layout: this.keysPipeline.getBindGroupLayout(0),
        entries: [
          { binding: 0, resource: { buffer: this.keyParams!, offset: i * PARAM_STRIDE, size: 32 } },
          { binding: 1, resource: { buffer: o.mesh.positions } },
          { binding: 2, resource: { buffer: o.mesh.indices } },
          { binding: 3, resource: { buffer: m.keys } },
          { binding: 4, resource: { buffer: m.values } },
        ],
      });
      const cp = encoder.beginComputePass({
        label: 'gpusort:sort',
        timestampWrites: timestamps ? { querySet: timestamps, beginningOfPassWriteIndex: 2 * i, endOfPassWriteIndex: 2 * i + 1 } : undefined,
      });
      cp.setPipeline(this.keysPipeline);
      cp.setBindGroup(0, keysGroup);
      cp.dispatchWorkgroups(...groupsFor(T));
      this.sorter.encode(cp, m.keys, m.values, T);
      cp.setPipeline(this.writePipeline);
      cp.setBindGroup(0, m.write);
      cp.dispatchWorkgroups(...groupsFor(T));
      cp.end();
      const pass = overTarget(encoder, target.view, 'gpusort:draw');
      pass.setPipeline(this.plain);
      pass.setBindGroup(0, group, [offsets[i]]);
      o.mesh.setVertexBuffers(pass);
      pass.setIndexBuffer(m.sorted, 'uint32');
      pass.drawIndexed(T * 3);
      pass.end();
      counters.drawCalls++;
      counters.triangles += T;
    });
    if (timestamps) encoder.resolveQuerySet(timestamps, 0, 2 * objects.length, this.queryBuffer!, 0);
    device.queue.submit([encoder.finish()]);
    counters.passes = 1;
    counters.extra = { sorts: objects.length };
    if (timestamps && objects.length) {
      const t = new BigUint64Array(await readBuffer(device, this.queryBuffer!, 16 * objects.length));
      let ns = 0;
      for (let i = 0; i < objects.length; i++) ns += Number(t[2 * i + 1] - t[2 * i]);
      counters.extra.sortMs = ns / 1e6;
    }
    return counters;
  }

  /** One sort for all objects (option batch; see the class comment). */
  private async renderBatch(_frame: Frame, objects: readonly WebGpuObject[], target: WebGpuTarget, group: GPUBindGroup, offsets: number[], counters: FrameCounters): Promise<FrameCounters> {
    const device = this.ctx.device;
    const bases: number[] = [];
    let total = 0;
    for (const o of objects) {
      if (!this.meshes.has(o.mesh)) throw new Error(`gpusort (WebGPU): mesh ${o.mesh.model.name} was not prepared`);
      bases.push(total);
      total += o.mesh.triangleCount;
    }
    if (objects.length > 0xffff) throw new Error(`gpusort (WebGPU): batch of ${objects.length} objects is over 65535`);
    const objectBits = objects.length > 1 ? 4 * Math.ceil(Math.log2(objects.length) / 4) : 0;
    const keys = this.batchKeys.ensure(Math.max(4, total * 4)).buffer;
    const values = this.batchValues.ensure(Math.max(4, total * 4)).buffer;
    const sorted = this.batchSorted.ensure(Math.max(4, total * 12)).buffer;
    const firstIds = this.batchFirstIds.ensure(Math.max(4, objects.length * 4)).buffer;
    device.queue.writeBuffer(firstIds, 0, new Uint32Array(bases.length ? bases : [0]));
    // Per object: key params (camera, T, base) and write params (T, base); then the object-key params.
    const p = new ArrayBuffer((2 * objects.length + 1) * PARAM_STRIDE);
    objects.forEach((o, i) => {
      const u = this.matrices.updateFor(_frame, o);
      new Float32Array(p, 2 * i * PARAM_STRIDE, 3).set(u.cameraModel);
      new Uint32Array(p, 2 * i * PARAM_STRIDE + 12, 2).set([o.mesh.triangleCount, bases[i]]);
      new Uint32Array(p, (2 * i + 1) * PARAM_STRIDE, 2).set([o.mesh.triangleCount, bases[i]]);
    });
    new Uint32Array(p, 2 * objects.length * PARAM_STRIDE, 2).set([total, objects.length]);
    const params = this.batchParams.ensure(p.byteLength).buffer;
    device.queue.writeBuffer(params, 0, p);
    this.sorter.reserve(total);
    const timestamps = this.timing ? this.timestamps(1) : null;
    const encoder = device.createCommandEncoder({ label: 'gpusort:batch' });
    let cp = encoder.beginComputePass({ label: 'gpusort:batch-sort', timestampWrites: timestamps ? { querySet: timestamps, beginningOfPassWriteIndex: 0 } : undefined });
    objects.forEach((o, i) => {
      cp.setPipeline(this.keysPipeline);
      cp.setBindGroup(0, device.createBindGroup({
        layout: this.keysPipeline.getBindGroupLayout(0),
        entries: [
          { binding: 0, resource: { buffer: params, offset: 2 * i * PARAM_STRIDE, size: 32 } },
          { binding: 1, resource: { buffer: o.mesh.positions } },
          { binding: 2, resource: { buffer: o.mesh.indices } },
          { binding: 3, resource: { buffer: keys } },
          { binding: 4, resource: { buffer: values } },
        ],
      }));
      cp.dispatchWorkgroups(...groupsFor(o.mesh.triangleCount));
    });
    this.sorter.encode(cp, keys, values, total);
    if (objectBits > 0) {
      cp.setPipeline(this.objectKeysPipeline);
      cp.setBindGroup(0, device.createBindGroup({
        layout: this.objectKeysPipeline.getBindGroupLayout(0),
        entries: [
          { binding: 0, resource: { buffer: params, offset: 2 * objects.length * PARAM_STRIDE, size: 8 } },
          { binding: 1, resource: { buffer: firstIds } },
          { binding: 2, resource: { buffer: values } },
          { binding: 3, resource: { buffer: keys } },
        ],
      }));
      cp.dispatchWorkgroups(...groupsFor(total));
      this.sorter.encode(cp, keys, values, total, objectBits);
      cp.end();
      // An odd digit count leaves the result in the sorter's scratch: copy it back between passes.
      this.sorter.finish(encoder, keys, values, total, objectBits);
      cp = encoder.beginComputePass({ label: 'gpusort:batch-write', timestampWrites: timestamps ? { querySet: timestamps, endOfPassWriteIndex: 1 } : undefined });
    }
    objects.forEach((o, i) => {
      cp.setPipeline(this.writePipeline);
      cp.setBindGroup(0, device.createBindGroup({
        layout: this.writePipeline.getBindGroupLayout(0),
        entries: [
          { binding: 0, resource: { buffer: params, offset: (2 * i + 1) * PARAM_STRIDE, size: 8 } },
          { binding: 1, resource: { buffer: o.mesh.indices } },
          { binding: 2, resource: { buffer: values } },
          { binding: 3, resource: { buffer: sorted } },
        ],
      }));
      cp.dispatchWorkgroups(...groupsFor(o.mesh.triangleCount));
    });
    if (timestamps && objectBits === 0) {
      cp.end();
      // One object: the sort's only pass; time it with a second, empty pass's end.
      encoder.beginComputePass({ label: 'gpusort:batch-end', timestampWrites: { querySet: timestamps, endOfPassWriteIndex: 1 } }).end();
    } else cp.end();
    const pass = overTarget(encoder, target.view, 'gpusort:batch-draw');
    pass.setPipeline(this.plain);
    pass.setIndexBuffer(sorted, 'uint32');
    objects.forEach((o, i) => {
      pass.setBindGroup(0, group, [offsets[i]]);
      o.mesh.setVertexBuffers(pass);
      pass.drawIndexed(o.mesh.triangleCount * 3, 1, 3 * bases[i]);
      counters.drawCalls++;
      counters.triangles += o.mesh.triangleCount;
    });
    pass.end();
    if (timestamps) encoder.resolveQuerySet(timestamps, 0, 2, this.queryBuffer!, 0);
    device.queue.submit([encoder.finish()]);
    counters.passes = 1;
    counters.extra = { sorts: objects.length ? 1 : 0, batched: true };
    if (timestamps) {
      const t = new BigUint64Array(await readBuffer(device, this.queryBuffer!, 16));
      counters.extra.sortMs = Number(t[1] - t[0]) / 1e6;
    }
    return counters;
  }

  private timestamps(objects: number): GPUQuerySet | null {
    if (objects === 0) return null;
    if (!this.querySet || this.querySet.count < 2 * objects) {
      this.querySet?.destroy();
      this.queryBuffer?.destroy();
      this.querySet = this.ctx.device.createQuerySet({ label: 'gpusort:time', type: 'timestamp', count: 2 * objects });
      this.queryBuffer = this.ctx.device.createBuffer({ label: 'gpusort:time', size: 16 * objects, usage: GPUBufferUsage.QUERY_RESOLVE | GPUBufferUsage.COPY_SRC });
    }
    return this.querySet;
  }

  destroy(): void {
    for (const m of [...this.meshes.keys()]) this.release(m);
    this.sorter.destroy();
    this.draws.destroy();
    this.keyParams?.destroy();
    for (const b of [this.batchKeys, this.batchValues, this.batchSorted, this.batchFirstIds, this.batchParams]) b.destroy();
    this.querySet?.destroy();
    this.queryBuffer?.destroy();
    this.keyParams = null;
  }
}

export const webGpuSortMethod: WebGpuMethodDescriptor = {
  id: 'gpusort',
  label: 'Per-frame triangle sort on the GPU (radix), WebGPU',
  description: 'Every frame, per object: centroid-distance keys, a GPU radix sort and the sorted index buffer in compute, then one draw.',
  create: (ctx, options) => new WebGpuSortMethod(ctx, options),
};
