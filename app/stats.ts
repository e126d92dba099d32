// Running averages of the statistics the report's menu shows (section 4.4): frame rate, mean
// CPU and GPU time per frame, since page load or the last change relevant to performance.
import type { FrameCounters } from '../src/core/counters';

export interface StatsSnapshot {
  /** Seconds since the last reset. */
  seconds: number;
  frames: number;
  fps: number;
  /** Mean JS time per frame around the render call, ms; null before the first frame. */
  cpuMs: number | null;
  /** Mean GPU time per frame (timer queries), ms; null when unavailable or none resolved yet. */
  gpuMs: number | null;
  gpuAvailable: boolean;
  /** What the last frame submitted. */
  passes: number;
  drawCalls: number;
  triangles: number;
  /** The last frame's method-specific counters (e.g. octosort:scope=scene's cells drawn and clipped), if any. */
  extra: Record<string, number | string | boolean> | null;
  /** GPU bytes the method and the scene's meshes hold. */
  bytes: number;
}

/**
 * Totals, not per-frame samples: nothing is allocated per frame and the means are exact.
 *
 * GPU results arrive a few frames late, so after a reset the first results still belong to
 * frames rendered before it. The accumulator counts queries submitted and results received
 * and drops as many results as were in flight at the reset. (A result lost to a disjoint event
 * makes it drop one too many, which only delays the first GPU figure by a frame.)
 */
export class StatsAccumulator {
  private start = 0;
  private frames = 0;
  private cpuTotal = 0;
  private gpuTotal = 0;
  private gpuCount = 0;
  private submitted = 0;
  private received = 0;
  private skipGpu = 0;
  private readonly last: FrameCounters = { passes: 0, drawCalls: 0, triangles: 0 };
  bytes = 0;
  gpuAvailable = false;

  constructor(now: number) {
    this.start = now;
  }

  reset(now: number): void {
    this.start = now;
    this.frames = 0;
    this.cpuTotal = 0;
    this.gpuTotal = 0;
    this.gpuCount = 0;
    this.skipGpu = this.submitted - this.received;
  }

  /** After a lost context every pending query is gone: nothing is in flight any more. */
  forgetPendingGpu(): void {
    this.received = this.submitted;
    this.skipGpu = 0;
  }

  addFrame(cpuMs: number, counters: FrameCounters, gpuQuerySubmitted: boolean): void {
    this.frames++;
    this.cpuTotal += cpuMs;
    this.last.passes = counters.passes;
    this.last.drawCalls = counters.drawCalls;
    this.last.triangles = counters.triangles;
    this.last.extra = counters.extra;
    if (gpuQuerySubmitted) this.submitted++;
  }

  addGpuResults(ms: readonly number[]): void {
    for (const t of ms) {
      this.received++;
      if (this.skipGpu > 0) {
        this.skipGpu--;
        continue;
      }
      this.gpuTotal += t;
      this.gpuCount++;
    }
  }

  snapshot(now: number): StatsSnapshot {
    const seconds = Math.max(0, (now - this.start) / 1000);
    return {
      seconds,
      frames: this.frames,
      fps: seconds > 0 ? this.frames / seconds : 0,
      cpuMs: this.frames > 0 ? this.cpuTotal / this.frames : null,
      gpuMs: this.gpuAvailable && this.gpuCount > 0 ? this.gpuTotal / this.gpuCount : null,
      gpuAvailable: this.gpuAvailable,
      passes: this.last.passes,
      drawCalls: this.last.drawCalls,
      triangles: this.last.triangles,
      extra: this.last.extra ? { ...this.last.extra } : null,
      bytes: this.bytes,
    };
  }
}

export function formatMs(ms: number | null, unavailable = 'n/a'): string {
  return ms === null ? unavailable : `${ms.toFixed(2)} ms`;
}

export function formatMB(bytes: number): string {
  return `${(bytes / 1e6).toFixed(bytes < 1e7 ? 2 : 1)} MB`;
}

export function formatCount(n: number): string {
  return n.toLocaleString('en-US');
}
