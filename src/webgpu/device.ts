/**
 * The WebGPU device layer: one adapter and device with the optional features the methods
 * want, error reporting, and loss and recovery.
 *
 * Optional features (each method reads `caps`, never the adapter):
 *   clip-distances   octosort's geometric octant clipping (WGSL `enable clip_distances;`);
 *                    without it octosort discards by the ray test alone (same image, more
 *                    fragments), as WebGL2 does without WEBGL_clip_cull_distance.
 *   timestamp-query  GPU time of passes (gpusort's sort time); without it, no GPU times.
 * A feature the adapter lacks, or that the caller turns off (`disable`, for tests of the
 * fallback paths), is recorded in `fallbacks` with the reason.
 *
 * Errors: every uncaptured error (validation, out of memory, internal) is kept in `errors`
 * and reported once to the console; `scoped` runs work inside validation and out-of-memory
 * error scopes and throws the first error with its label, so a caller finds out which call
 * failed. A lost device (`device.destroy()`, a driver reset) is recorded in `losses` and
 * `restore()` requests a fresh device; resources are rebuilt by their owners from the CPU
 * data they keep (see WebGpuScene and the methods: all of them are made again, not patched).
 */

export type OptionalFeature = 'clip-distances' | 'timestamp-query';
export const OPTIONAL_FEATURES: readonly OptionalFeature[] = ['clip-distances', 'timestamp-query'];

export interface WebGpuCaps {
  clipDistances: boolean;
  timestampQuery: boolean;
  maxStorageBufferBindingSize: number;
  maxBufferSize: number;
  maxComputeWorkgroupsPerDimension: number;
  /** Adapter description (vendor / architecture), e.g. 'google / swiftshader'. */
  adapter: string;
}

export interface FeatureFallback {
  feature: OptionalFeature;
  reason: string;
}

export interface DeviceLoss {
  reason: string;
  message: string;
}

export interface WebGpuContextOptions {
  /** Optional features not to request even where the adapter has them (testing fallbacks). */
  disable?: readonly OptionalFeature[];
  powerPreference?: GPUPowerPreference;
}

/** Why WebGPU cannot run here, as a sentence; null when navigator.gpu exists. */
export function webGpuUnavailableReason(): string | null {
  if (typeof navigator === 'undefined' || !('gpu' in navigator) || !navigator.gpu) {
    return 'WebGPU is not available: navigator.gpu is missing (an older browser, a non-secure context, or WebGPU turned off)';
  }
  return null;
}

export class WebGpuError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'WebGpuError';
  }
}

export class WebGpuContext {
  readonly errors: string[] = [];
  readonly losses: DeviceLoss[] = [];
  private lostListeners: Array<(loss: DeviceLoss) => void> = [];

  private constructor(
    private adapterRef: GPUAdapter,
    private deviceRef: GPUDevice,
    readonly caps: WebGpuCaps,
    readonly fallbacks: readonly FeatureFallback[],
    private readonly options: WebGpuContextOptions,
  ) {
    this.watch(deviceRef);
  }

  static async create(options: WebGpuContextOptions = {}): Promise<WebGpuContext> {
    const missing = webGpuUnavailableReason();
    if (missing) throw new WebGpuError(missing);
    const { adapter, device, caps, fallbacks } = await requestDevice(options);
    return new WebGpuContext(adapter, device, caps, fallbacks, options);
  }

  get device(): GPUDevice {
    return this.deviceRef;
  }

  get adapter(): GPUAdapter {
    return this.adapterRef;
  }

  /** True once the current device is lost, until `restore()`. */
  lost = false;

  onLost(listener: (loss: DeviceLoss) => void): void {
    this.lostListeners.push(listener);
  }

  /** A fresh adapter and device after a loss (the caps must match: methods were built for them). */
  async restore(): Promise<void> {
    const { adapter, device, caps } = await requestDevice(this.options);
    for (const k of ['clipDistances', 'timestampQuery'] as const) {
      if (caps[k] !== this.caps[k]) throw new WebGpuError(`WebGPU: the restored device differs from the lost one in ${k}`);
    }
    this.adapterRef = adapter;
    this.deviceRef = device;
    this.lost = false;
    this.watch(device);
  }

  /**
   * Runs `fn` inside validation and out-of-memory error scopes and throws the first error
   * either caught, prefixed with `label`. Awaiting it waits for the GPU timeline to report.
   */
  async scoped<T>(label: string, fn: () => T | Promise<T>): Promise<T> {
    const d = this.deviceRef;
    d.pushErrorScope('out-of-memory');
    d.pushErrorScope('validation');
    let result: T;
    try {
      result = await fn();
    } finally {
      const validation = await d.popErrorScope();
      const oom = await d.popErrorScope();
      const e = validation ?? oom;
      if (e) throw new WebGpuError(`${label}: ${e.message}`);
    }
    return result;
  }

  destroy(): void {
    this.deviceRef.destroy();
  }

  private watch(device: GPUDevice): void {
    device.onuncapturederror = (ev: GPUUncapturedErrorEvent) => {
      const text = `WebGPU ${ev.error.constructor.name}: ${ev.error.message}`;
      this.errors.push(text);
      console.error(text);
    };
    void device.lost.then((info) => {
      if (device !== this.deviceRef) return;
      this.lost = true;
      const loss = { reason: String(info.reason), message: info.message };
      this.losses.push(loss);
      console.warn(`WebGPU device lost (${loss.reason}): ${loss.message}`);
      for (const l of this.lostListeners) l(loss);
    });
  }
}

async function requestDevice(options: WebGpuContextOptions): Promise<{ adapter: GPUAdapter; device: GPUDevice; caps: WebGpuCaps; fallbacks: FeatureFallback[] }> {
  const adapter = await navigator.gpu.requestAdapter({ powerPreference: options.powerPreference });
  if (!adapter) throw new WebGpuError('WebGPU: navigator.gpu.requestAdapter() found no adapter (no usable GPU or software fallback)');
  const fallbacks: FeatureFallback[] = [];
  const features: GPUFeatureName[] = [];
  for (const f of OPTIONAL_FEATURES) {
    if ((options.disable ?? []).includes(f)) fallbacks.push({ feature: f, reason: `${f} turned off by the caller` });
    else if (!adapter.features.has(f)) fallbacks.push({ feature: f, reason: `the adapter has no ${f}` });
    else features.push(f);
  }
  const l = adapter.limits;
  // The largest limits the adapter allows for what the methods size by: A-buffer nodes and
  // radix sort buffers grow up to them (the defaults, 128 MiB / 256 MiB, would tile sooner).
  const device = await adapter.requestDevice({
    requiredFeatures: features,
    requiredLimits: {
      maxStorageBufferBindingSize: l.maxStorageBufferBindingSize,
      maxBufferSize: l.maxBufferSize,
      maxStorageBuffersPerShaderStage: Math.min(l.maxStorageBuffersPerShaderStage, 8),
    },
    label: 'octosort',
  });
  const info = adapter.info;
  const caps: WebGpuCaps = {
    clipDistances: features.includes('clip-distances'),
    timestampQuery: features.includes('timestamp-query'),
    maxStorageBufferBindingSize: device.limits.maxStorageBufferBindingSize,
    maxBufferSize: device.limits.maxBufferSize,
    maxComputeWorkgroupsPerDimension: device.limits.maxComputeWorkgroupsPerDimension,
    adapter: info ? `${info.vendor} / ${info.architecture}${info.description ? ` (${info.description})` : ''}` : 'unknown',
  };
  return { adapter, device, caps, fallbacks };
}
