import commonWgsl from './shaders/radix-common.wgsl?raw';
import countWgsl from './shaders/radix-count.wgsl?raw';
import scanWgsl from './shaders/radix-scan.wgsl?raw';
import scatterWgsl from './shaders/radix-scatter.wgsl?raw';

/** Elements per workgroup block (radix-common.wgsl). */
export const RADIX_BLOCK = 4096;
const DIGIT_BITS = 4;
const PARAM_STRIDE = 256;

interface SortBinding {
  keys: GPUBuffer;
  values: GPUBuffer;
  n: number;
  passes: number;
  params: GPUBuffer;
  /** Per pass: [count, scan, scatter] bind groups. */
  groups: GPUBindGroup[][];
}

/**
 * A stable LSD radix sort of u32 keys with u32 values, on the GPU, ascending, in place
 * (the sorted keys and values end up in the caller's buffers). 4-bit digits: per digit a
 * count pass (each 4096-element block's digit histogram), a one-workgroup scan of all
 * histograms and a stable scatter; 8 digits for 32-bit keys, fewer with `keyBits`. An even
 * digit count leaves the result where it started; an odd one is copied back.
 *
 * Memory: scratch keys and values (8 bytes per element) and 64 bytes per block of
 * histograms, grown to the largest n sorted and kept. Limits: n <= 65535 blocks of 4096
 * (268M) and each buffer within maxStorageBufferBindingSize.
 *
 * Why 4-bit digits rather than 8: the scatter ranks its elements through a 16 x 128
 * workgroup table (8 KiB); with 256 digits that table would not fit workgroup memory, and
 * ranking without it needs subgroup operations, which this sort avoids so that every adapter runs it.
 */
export class RadixSorter {
  private readonly count: GPUComputePipeline;
  private readonly scan: GPUComputePipeline;
  private readonly scatter: GPUComputePipeline;
  private scratchKeys: GPUBuffer | null = null;
  private scratchValues: GPUBuffer | null = null;
  private hist: GPUBuffer | null = null;
  private readonly bindings = new Map<string, SortBinding>();
  /** Buffers replaced by growth while commands using them may still be unsubmitted; freed by `reserve`. */
  private retired: GPUBuffer[] = [];

  constructor(private readonly device: GPUDevice) {
    const make = (label: string, code: string) =>
      device.createComputePipeline({ label: `radix:${label}`, layout: 'auto', compute: { module: device.createShaderModule({ label: `radix:${label}`, code: `${commonWgsl}\n${code}` }), entryPoint: 'main' } });
    this.count = make('count', countWgsl);
    this.scan = make('scan', scanWgsl);
    this.scatter = make('scatter', scatterWgsl);
  }

  get byteLength(): number {
    let n = (this.scratchKeys?.size ?? 0) + (this.scratchValues?.size ?? 0) + (this.hist?.size ?? 0);
    for (const b of this.bindings.values()) n += b.params.size;
    return n;
  }

  /**
   * Encodes the sort of the first n (key, value) pairs of the two buffers (STORAGE usage, at
   * least n u32 each) into `pass`. Keys must differ only in their low `keyBits` bits.
   */
  encode(pass: GPUComputePassEncoder, keys: GPUBuffer, values: GPUBuffer, n: number, keyBits = 32): void {
    if (!Number.isInteger(n) || n < 0) throw new Error(`radix sort: n=${n} is not a count`);
    if (n <= 1) return;
    const blocks = Math.ceil(n / RADIX_BLOCK);
    if (blocks > 65535) throw new Error(`radix sort: ${n} keys exceed 65535 blocks of ${RADIX_BLOCK}`);
    if (keys.size < n * 4 || values.size < n * 4) throw new Error(`radix sort: buffers of ${keys.size} and ${values.size} bytes hold fewer than ${n} u32`);
    const b = this.binding(keys, values, n, Math.ceil(keyBits / DIGIT_BITS));
    for (let p = 0; p < b.passes; p++) {
      const [count, scan, scatter] = b.groups[p];
      pass.setPipeline(this.count);
      pass.setBindGroup(0, count);
      pass.dispatchWorkgroups(blocks);
      pass.setPipeline(this.scan);
      pass.setBindGroup(0, scan);
      pass.dispatchWorkgroups(1);
      pass.setPipeline(this.scatter);
      pass.setBindGroup(0, scatter);
      pass.dispatchWorkgroups(blocks);
    }
  }

  /** After `encode` with an odd digit count the result is in the scratch: copy it back (outside a pass). */
  finish(encoder: GPUCommandEncoder, keys: GPUBuffer, values: GPUBuffer, n: number, keyBits = 32): void {
    if (n <= 1 || Math.ceil(keyBits / DIGIT_BITS) % 2 === 0) return;
    encoder.copyBufferToBuffer(this.scratchKeys!, 0, keys, 0, n * 4);
    encoder.copyBufferToBuffer(this.scratchValues!, 0, values, 0, n * 4);
  }

  /**
   * Grows the scratch for sorts of up to n pairs and frees what earlier growth replaced.
   * Call it before encoding a batch of sorts (a frame): growth in the middle of a batch
   * cannot free the old scratch, which commands encoded earlier still use.
   */
  reserve(n: number): void {
    for (const b of this.retired) b.destroy();
    this.retired = [];
    this.ensureScratch(n);
  }

  /** One compute pass sorting the pairs, plus the copy back for an odd digit count. */
  sort(encoder: GPUCommandEncoder, keys: GPUBuffer, values: GPUBuffer, n: number, keyBits = 32): void {
    this.reserve(n);
    const pass = encoder.beginComputePass({ label: 'radix sort' });
    this.encode(pass, keys, values, n, keyBits);
    pass.end();
    this.finish(encoder, keys, values, n, keyBits);
  }

  destroy(): void {
    for (const b of this.retired) b.destroy();
    this.retired = [];
    this.scratchKeys?.destroy();
    this.scratchValues?.destroy();
    this.hist?.destroy();
    for (const b of this.bindings.values()) b.params.destroy();
    this.bindings.clear();
    this.scratchKeys = this.scratchValues = this.hist = null;
  }

  /** Forgets the bind groups made for these buffers (the caller is about to destroy them). */
  forget(keys: GPUBuffer): void {
    for (const [k, b] of this.bindings) if (b.keys === keys) (this.retired.push(b.params), this.bindings.delete(k));
  }

  private binding(keys: GPUBuffer, values: GPUBuffer, n: number, passes: number): SortBinding {
    this.ensureScratch(n);
    const key = `${keys.label}|${values.label}|${n}|${passes}`;
    const found = this.bindings.get(key);
    if (found && found.keys === keys && found.values === values) return found;
    if (found) this.retired.push(found.params);
    const device = this.device;
    const blocks = Math.ceil(n / RADIX_BLOCK);
    const params = device.createBuffer({ label: 'radix:params', size: PARAM_STRIDE * passes, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST });
    const data = new Uint32Array((PARAM_STRIDE / 4) * passes);
    for (let p = 0; p < passes; p++) data.set([n, blocks, p * DIGIT_BITS, 0], (p * PARAM_STRIDE) / 4);
    device.queue.writeBuffer(params, 0, data);
    const hist = this.hist!;
    const histBytes = blocks * 16 * 4;
    const groups: GPUBindGroup[][] = [];
    for (let p = 0; p < passes; p++) {
      const [srcK, srcV, dstK, dstV] = p % 2 === 0 ? [keys, values, this.scratchKeys!, this.scratchValues!] : [this.scratchKeys!, this.scratchValues!, keys, values];
      const uniform = { buffer: params, offset: p * PARAM_STRIDE, size: 16 };
      const whole = (buffer: GPUBuffer) => ({ buffer, offset: 0, size: n * 4 });
      groups.push([
        device.createBindGroup({ layout: this.count.getBindGroupLayout(0), entries: [{ binding: 0, resource: uniform }, { binding: 1, resource: whole(srcK) }, { binding: 2, resource: { buffer: hist, size: histBytes } }] }),
        device.createBindGroup({ layout: this.scan.getBindGroupLayout(0), entries: [{ binding: 0, resource: uniform }, { binding: 1, resource: { buffer: hist, size: histBytes } }] }),
        device.createBindGroup({
          layout: this.scatter.getBindGroupLayout(0),
          entries: [
            { binding: 0, resource: uniform },
            { binding: 1, resource: whole(srcK) },
            { binding: 2, resource: whole(srcV) },
            { binding: 3, resource: { buffer: hist, size: histBytes } },
            { binding: 4, resource: whole(dstK) },
            { binding: 5, resource: whole(dstV) },
          ],
        }),
      ]);
    }
    const b = { keys, values, n, passes, params, groups };
    this.bindings.set(key, b);
    return b;
  }

  private ensureScratch(n: number): void {
    const bytes = n * 4;
    const histBytes = Math.ceil(n / RADIX_BLOCK) * 16 * 4;
    if (this.scratchKeys && this.scratchKeys.size >= bytes && this.hist!.size >= histBytes) return;
    // Growing invalidates every bind group over the old scratch; the old buffers are retired,
    // not destroyed, as sorts encoded earlier in this batch may still use them.
    for (const b of this.bindings.values()) this.retired.push(b.params);
    this.bindings.clear();
    for (const b of [this.scratchKeys, this.scratchValues, this.hist]) if (b) this.retired.push(b);
    let size = 1024;
    while (size < bytes) size *= 2;
    const usage = GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST;
    this.scratchKeys = this.device.createBuffer({ label: 'radix:scratch-keys', size, usage });
    this.scratchValues = this.device.createBuffer({ label: 'radix:scratch-values', size, usage });
    this.hist = this.device.createBuffer({ label: 'radix:hist', size: Math.max(256, (size / RADIX_BLOCK) * 64), usage: GPUBufferUsage.STORAGE });
  }
}
