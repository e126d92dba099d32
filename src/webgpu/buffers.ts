/** Small helpers for buffers the WebGPU methods make; every buffer is labelled. */

export function createBufferWith(device: GPUDevice, label: string, data: ArrayBufferView, usage: GPUBufferUsageFlags): GPUBuffer {
  // mappedAtCreation needs a size that is a multiple of 4; index data of 16 bits may not be.
  const size = Math.max(4, Math.ceil(data.byteLength / 4) * 4);
  const buffer = device.createBuffer({ label, size, usage, mappedAtCreation: true });
  new Uint8Array(buffer.getMappedRange()).set(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  buffer.unmap();
  return buffer;
}

/** Reads `size` bytes of a buffer (COPY_SRC) back to the CPU. */
export async function readBuffer(device: GPUDevice, source: GPUBuffer, size = source.size, offset = 0): Promise<ArrayBuffer> {
  const staging = device.createBuffer({ label: `${source.label}:readback`, size, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ });
  const encoder = device.createCommandEncoder({ label: 'readback' });
  encoder.copyBufferToBuffer(source, offset, staging, 0, size);
  device.queue.submit([encoder.finish()]);
  await staging.mapAsync(GPUMapMode.READ);
  const copy = staging.getMappedRange().slice(0);
  staging.destroy();
  return copy;
}

/**
 * A buffer that grows (to a power of two, never shrinks) when asked for more bytes; its
 * contents are not kept across growth (callers rewrite them every frame).
 */
export class GrowableBuffer {
  private buffer: GPUBuffer | null = null;

  constructor(private readonly device: GPUDevice, readonly label: string, private readonly usage: GPUBufferUsageFlags) {}

  /** The buffer, at least `bytes` long. `changed` tells the caller to rebuild bind groups. */
  ensure(bytes: number): { buffer: GPUBuffer; changed: boolean } {
    if (this.buffer && this.buffer.size >= bytes) return { buffer: this.buffer, changed: false };
    this.buffer?.destroy();
    let size = 256;
    while (size < bytes) size *= 2;
    this.buffer = this.device.createBuffer({ label: this.label, size, usage: this.usage });
    return { buffer: this.buffer, changed: true };
  }

  get byteLength(): number {
    return this.buffer?.size ?? 0;
  }

  destroy(): void {
    this.buffer?.destroy();
    this.buffer = null;
  }
}
