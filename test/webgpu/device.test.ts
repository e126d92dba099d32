// The WebGPU device layer's refusals, in Node: no navigator.gpu, and an adapter request that
// finds nothing, each a clear WebGpuError (the browser tests cover the working paths).
import { afterEach, describe, expect, it } from 'vitest';
import { WebGpuContext, WebGpuError, webGpuUnavailableReason } from '../../src/webgpu/device';

const g = globalThis as { navigator?: unknown };
const original = Object.getOwnPropertyDescriptor(globalThis, 'navigator');

afterEach(() => {
  if (original) Object.defineProperty(globalThis, 'navigator', original);
  else delete g.navigator;
});

function setNavigator(value: unknown): void {
  Object.defineProperty(globalThis, 'navigator', { value, configurable: true, writable: true });
}

describe('WebGpuContext.create', () => {
  it('says navigator.gpu is missing where it is', async () => {
    setNavigator({});
    expect(webGpuUnavailableReason()).toMatch(/navigator\.gpu is missing/);
    await expect(WebGpuContext.create()).rejects.toThrow(WebGpuError);
    await expect(WebGpuContext.create()).rejects.toThrow(/navigator\.gpu is missing/);
  });

  it('says no adapter was found when requestAdapter gives none', async () => {
    setNavigator({ gpu: { requestAdapter: async () => null } });
    expect(webGpuUnavailableReason()).toBeNull();
    await expect(WebGpuContext.create()).rejects.toThrow(/requestAdapter\(\) found no adapter/);
  });
});
