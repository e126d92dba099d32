import { seededRandom } from '../src/core/view';
import { createBufferWith, readBuffer } from '../src/webgpu/buffers';
import type { WebGpuContext } from '../src/webgpu/device';
import { RadixSorter } from '../src/webgpu/radix-sort';
import type { RadixCheckRequest, RadixCheckResult } from './webgpu-api';

const sorters = new WeakMap<GPUDevice, RadixSorter>();

/** Keys of a radix check, made the same way for the GPU and the CPU sort. */
export function checkKeys(req: RadixCheckRequest): Uint32Array {
  const rand = seededRandom(req.seed);
  const keys = new Uint32Array(req.n);
  const bits = req.bits ?? 4;
  for (let i = 0; i < req.n; i++) {
    const r = Math.floor(rand() * 4294967296) >>> 0;
    if (req.kind === 'random') keys[i] = r;
    else if (req.kind === 'equal') keys[i] = 0xdeadbeef;
    else if (req.kind === 'top') keys[i] = ((r >>> (32 - bits)) << (32 - bits)) >>> 0;
    else keys[i] = r % 7;
  }
  return keys;
}

/**
 * Sorts the request's keys (values: 0..n-1) on the GPU and compares with a stable CPU sort
 * (Array.prototype.sort is stable; ties keep index order).
 */
export async function radixCheck(ctx: WebGpuContext, req: RadixCheckRequest): Promise<RadixCheckResult> {
  const device = ctx.device;
  const keys = checkKeys(req);
  const values = Uint32Array.from({ length: req.n }, (_, i) => i);
  const usage = GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST;
  // One sorter per device: its pipelines compile once for all checks.
  let sorter = sorters.get(device);
  if (!sorter) sorters.set(device, (sorter = new RadixSorter(device)));
  const kb = createBufferWith(device, 'check:keys', keys, usage);
  const vb = createBufferWith(device, 'check:values', values, usage);
  try {
    const [gpuKeys, gpuValues] = await ctx.scoped('radix sort', async () => {
      const encoder = device.createCommandEncoder({ label: 'radix check' });
      sorter.sort(encoder, kb, vb, req.n);
      device.queue.submit([encoder.finish()]);
      return [new Uint32Array(await readBuffer(device, kb, Math.max(4, req.n * 4))), new Uint32Array(await readBuffer(device, vb, Math.max(4, req.n * 4)))];
    });
    const order = Array.from(values).sort((a, b) => keys[a] - keys[b] || a - b);
    let mismatches = 0, firstMismatch = -1, unstable = 0;
    const seen = new Uint8Array(req.n);
    let permutation = true;
    for (let i = 0; i < req.n; i++) {
      if (gpuValues[i] !== order[i] || gpuKeys[i] !== keys[order[i]]) {
        mismatches++;
        if (firstMismatch < 0) firstMismatch = i;
      }
      if (i > 0 && gpuKeys[i] === gpuKeys[i - 1] && gpuValues[i] < gpuValues[i - 1]) unstable++;
      const v = gpuValues[i];
      if (v >= req.n || seen[v]) permutation = false;
      else seen[v] = 1;
    }
    return { n: req.n, mismatches, firstMismatch, unstable, permutation, distinctKeys: new Set(keys).size };
  } finally {
    kb.destroy();
    vb.destroy();
    sorter.forget(kb);
  }
}
