// The contract between the headless WebGPU page (webgpu.html) and its drivers (tests, the
// CLI's --backend webgpu). Requests and results are render.html's (render-api.ts), so the
// same request renders on both backends and the images compare directly.
import type { DeviceLoss, FeatureFallback, OptionalFeature, WebGpuCaps } from '../src/webgpu/device';
import type { RenderRequest, RenderResult } from './render-api';

export interface WebGpuStatus {
  /** Why WebGPU cannot run (no navigator.gpu, no adapter), else null. */
  unavailable: string | null;
  caps: WebGpuCaps | null;
  fallbacks: FeatureFallback[];
  /** Uncaptured device errors since the page opened (validation, out of memory, internal). */
  errors: string[];
  losses: DeviceLoss[];
  methods: string[];
}

/** A radix-sort check: keys made in the page (so 2^20 keys need not cross the wire), sorted on the GPU and on the CPU. */
export interface RadixCheckRequest {
  n: number;
  /** 'random' 32-bit, 'equal' all one key, 'top' differing only in the top `bits` bits, 'few' few distinct keys (ties). */
  kind: 'random' | 'equal' | 'top' | 'few';
  bits?: number;
  seed: number;
}

export interface RadixCheckResult {
  n: number;
  /** Positions where the GPU's (key, value) differs from the CPU's stable sort. */
  mismatches: number;
  firstMismatch: number;
  /** Values out of order among equal keys (instability), counted on the GPU's output. */
  unstable: number;
  /** True if the GPU's values are a permutation of 0..n-1. */
  permutation: boolean;
  distinctKeys: number;
}

export interface OctosortWebGpuApi {
  status(): WebGpuStatus;
  /** Makes a fresh context, e.g. with optional features turned off; drops every cached resource. */
  restart(options: { disable?: OptionalFeature[] }): Promise<WebGpuStatus>;
  render(request: RenderRequest): Promise<RenderResult>;
  /** Destroys the device, waits for the loss report, restores and rebuilds on the next render. */
  destroyDevice(): Promise<WebGpuStatus>;
  radixCheck(request: RadixCheckRequest): Promise<RadixCheckResult>;
}
