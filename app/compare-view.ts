// The compare view's GPU side: the chosen method and the ground truth render the same frame
// into two offscreen targets; the canvas shows the left half of one beside the right half of
// the other, and every MEASURE_INTERVAL_MS both are read back for the error figures. Nothing
// here exists while the view is off, so the normal frame pays nothing for it.
import { compareImages, coverageMask, errorOverlay, type ImageError } from '../src/core/metrics';
import { flipRows, type RgbaImage } from '../src/core/image';
import type { GlContext } from '../src/gl/context';
import { Framebuffer, formats } from '../src/gl/framebuffer';
import type { RenderTarget } from '../src/methods/types';

export const MEASURE_INTERVAL_MS = 500;

/** The error figure's threshold (pctOver2): the overlay marks exactly the pixels it counts. */
export const COMPARE_THRESHOLD = 2;

export interface CompareMeasurement {
  error: ImageError;
  /** Top-down overlay of the pixels off by more than 2/255 (see errorOverlay), or null when not asked for. */
  heatmap: RgbaImage | null;
}

interface Side {
  fb: Framebuffer;
  target: RenderTarget;
  pixels: Uint8Array;
}

export class CompareView {
  private readonly sides: [Side, Side];
  private lastMeasure = -Infinity;

  constructor(private readonly ctx: GlContext, width: number, height: number) {
    const rgba8 = formats(ctx.gl).rgba8;
    // No depth: every method draws colour only into the target it is given.
    this.sides = (['method', 'truth'] as const).map((name) => {
      const fb = new Framebuffer(ctx, `compare:${name}`, { colors: [rgba8], depth: null }, width, height);
      // A getter, not a copy: after a lost context the target rebuilds itself with a new handle.
      const target = {
        get framebuffer() {
          return fb.framebuffer;
        },
        get width() {
          return fb.width;
        },
        get height() {
          return fb.height;
        },
      };
      return { fb, target, pixels: new Uint8Array(width * height * 4) };
    }) as [Side, Side];
  }

  /** Where the chosen method draws. */
  get methodTarget(): RenderTarget {
    return this.sides[0].target;
  }

  /** Where the ground truth draws. */
  get truthTarget(): RenderTarget {
    return this.sides[1].target;
  }

  get byteLength(): number {
    return this.sides[0].fb.byteLength + this.sides[1].fb.byteLength;
  }

  resize(width: number, height: number): void {
    for (const s of this.sides) {
      s.fb.resize(width, height);
      if (s.pixels.length !== width * height * 4) s.pixels = new Uint8Array(width * height * 4);
    }
    this.lastMeasure = -Infinity;
  }

  /** Left half: the method; right half: the ground truth. */
  present(): void {
    const gl = this.ctx.gl;
    const { width: w, height: h } = this.sides[0].target;
    const mid = Math.floor(w / 2);
    gl.disable(gl.SCISSOR_TEST);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, null);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, this.sides[0].fb.framebuffer);
    gl.blitFramebuffer(0, 0, mid, h, 0, 0, mid, h, gl.COLOR_BUFFER_BIT, gl.NEAREST);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, this.sides[1].fb.framebuffer);
    gl.blitFramebuffer(mid, 0, w, h, mid, 0, w, h, gl.COLOR_BUFFER_BIT, gl.NEAREST);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
  }

  measureDue(now: number): boolean {
    return now - this.lastMeasure >= MEASURE_INTERVAL_MS;
  }

  /**
   * Reads both targets back and compares them over the pixels either drew on (`background`
   * 0..255), so empty screen does not dilute the figures. readPixels stalls the pipeline,
   * which is why this runs twice a second and not every frame.
   */
  measure(now: number, background: readonly [number, number, number], withHeatmap: boolean): CompareMeasurement {
    this.lastMeasure = now;
    const gl = this.ctx.gl;
    const images = this.sides.map((s) => {
      const { width, height } = s.target;
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, s.fb.framebuffer);
      gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, s.pixels);
      return { width, height, data: s.pixels };
    });
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
    const [test, reference] = images;
    const error = compareImages(reference, test, coverageMask(images, background));
    let heatmap: RgbaImage | null = null;
    if (withHeatmap) {
      heatmap = errorOverlay(reference, test, COMPARE_THRESHOLD);
      flipRows(heatmap.data, heatmap.width, heatmap.height);
    }
    return { error, heatmap };
  }

  dispose(): void {
    for (const s of this.sides) s.fb.dispose();
  }
}
