import { addCounters, emptyCounters, type FrameCounters } from '../core/counters';
import { backToFront } from '../core/scene';
import type { Frame, WebGpuMethod, WebGpuObject, WebGpuTarget } from './types';

/**
 * One frame of the scene with one WebGPU method, as renderScene does for WebGL2: clear the
 * target to the opaque background, order objects back to front by centre, let the method
 * composite them `load` times.
 */
export async function renderWebGpuScene(
  device: GPUDevice,
  method: WebGpuMethod,
  frame: Frame,
  objects: readonly WebGpuObject[],
  target: WebGpuTarget,
  options: { load?: number } = {},
): Promise<FrameCounters> {
  const encoder = device.createCommandEncoder({ label: 'clear' });
  const [r, g, b] = frame.background;
  encoder.beginRenderPass({ label: 'clear', colorAttachments: [{ view: target.view, loadOp: 'clear', clearValue: { r, g, b, a: 1 }, storeOp: 'store' }] }).end();
  device.queue.submit([encoder.finish()]);
  const sorted = backToFront(objects, frame.eye).map((i) => objects[i]);
  const total = emptyCounters();
  const load = Math.max(1, Math.floor(options.load ?? 1));
  for (let i = 0; i < load; i++) addCounters(total, await method.render(frame, sorted, target));
  return total;
}

/** An RGBA8 render target of the given size that can be read back (copy source). */
export function createTarget(device: GPUDevice, width: number, height: number, format: GPUTextureFormat = 'rgba8unorm'): WebGpuTarget & { destroy(): void } {
  const texture = device.createTexture({
    label: `target ${width}x${height}`,
    size: { width, height },
    format,
    usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC | GPUTextureUsage.TEXTURE_BINDING,
  });
  return { texture, view: texture.createView(), width, height, destroy: () => texture.destroy() };
}

/** The target's RGBA8 pixels, rows top to bottom (whichever way the target holds them), tightly packed. */
export async function readTarget(device: GPUDevice, target: WebGpuTarget): Promise<Uint8Array> {
  const { width, height } = target;
  // copyTextureToBuffer wants rows padded to 256 bytes.
  const rowBytes = Math.ceil((width * 4) / 256) * 256;
  const staging = device.createBuffer({ label: 'target readback', size: rowBytes * height, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ });
  const encoder = device.createCommandEncoder({ label: 'readback' });
  encoder.copyTextureToBuffer({ texture: target.texture }, { buffer: staging, bytesPerRow: rowBytes }, { width, height });
  device.queue.submit([encoder.finish()]);
  await staging.mapAsync(GPUMapMode.READ);
  const padded = new Uint8Array(staging.getMappedRange());
  const out = new Uint8Array(width * height * 4);
  const bottomUp = target.rowsBottomUp ?? true;
  for (let y = 0; y < height; y++) {
    const row = bottomUp ? height - 1 - y : y;
    out.set(padded.subarray(row * rowBytes, row * rowBytes + width * 4), y * width * 4);
  }
  staging.destroy();
  return out;
}
