import { createImage, type RgbaImage } from './image';

/**
 * Image error metrics for comparing a method's frame with the reference. All figures are on
 * the 0..255 scale and over RGB only: every rendered frame is opaque (alpha 255), so alpha
 * carries no information.
 */
export interface ImageError {
  /** Mean absolute error over the R, G and B channels of the counted pixels. */
  mae: number;
  /** 10 log10(255^2 / MSE), MSE over RGB channels; Infinity when the images are equal. */
  psnr: number;
  /** Percentage (0..100) of counted pixels whose largest channel |difference| exceeds 2. */
  pctOver2: number;
  /** Same, above 8. */
  pctOver8: number;
  /** Largest channel |difference| among counted pixels. */
  maxError: number;
  /** Pixels counted (those set in the mask, or all). */
  pixels: number;
}

function checkSameSize(a: RgbaImage, b: RgbaImage): void {
  if (a.width !== b.width || a.height !== b.height) {
    throw new Error(`image sizes differ: ${a.width}x${a.height} vs ${b.width}x${b.height}`);
  }
}

/**
 * Compares `test` with `reference` over the pixels where `mask` is non-zero (one byte per
 * pixel, top-down like the images; default: every pixel). With no pixel counted the result is
 * the "equal" one (mae 0, psnr Infinity), so an empty mask never fails a threshold by itself.
 */
export function compareImages(reference: RgbaImage, test: RgbaImage, mask?: Uint8Array): ImageError {
  checkSameSize(reference, test);
  const n = reference.width * reference.height;
  if (mask && mask.length !== n) throw new Error(`mask has ${mask.length} entries, the images ${n} pixels`);
  const a = reference.data, b = test.data;
  let sumAbs = 0, sumSq = 0, over2 = 0, over8 = 0, maxError = 0, pixels = 0;
  for (let p = 0; p < n; p++) {
    if (mask && !mask[p]) continue;
    pixels++;
    const o = p * 4;
    let worst = 0;
    for (let c = 0; c < 3; c++) {
      const d = Math.abs(a[o + c] - b[o + c]);
      sumAbs += d;
      sumSq += d * d;
      if (d > worst) worst = d;
    }
    if (worst > 2) over2++;
    if (worst > 8) over8++;
    if (worst > maxError) maxError = worst;
  }
  if (pixels === 0) return { mae: 0, psnr: Infinity, pctOver2: 0, pctOver8: 0, maxError: 0, pixels: 0 };
  const mse = sumSq / (pixels * 3);
  return {
    mae: sumAbs / (pixels * 3),
    psnr: mse === 0 ? Infinity : 10 * Math.log10((255 * 255) / mse),
    pctOver2: (100 * over2) / pixels,
    pctOver8: (100 * over8) / pixels,
    maxError,
    pixels,
  };
}

/**
 * Percentage (0..100) of the pixels set in `mask` (default: all) whose largest RGB channel
 * |difference| exceeds `limit` (0..255): compareImages' pctOver2 for any threshold.
 */
export function percentOver(reference: RgbaImage, test: RgbaImage, limit: number, mask?: Uint8Array): number {
  checkSameSize(reference, test);
  const n = reference.width * reference.height;
  if (mask && mask.length !== n) throw new Error(`mask has ${mask.length} entries, the images ${n} pixels`);
  const a = reference.data, b = test.data;
  let pixels = 0, over = 0;
  for (let p = 0; p < n; p++) {
    if (mask && !mask[p]) continue;
    pixels++;
    const o = p * 4;
    const worst = Math.max(Math.abs(a[o] - b[o]), Math.abs(a[o + 1] - b[o + 1]), Math.abs(a[o + 2] - b[o + 2]));
    if (worst > limit) over++;
  }
  return pixels ? (100 * over) / pixels : 0;
}

/**
 * 1 where any of `images` differs from the background colour (0..255 RGB) at that pixel,
 * else 0: the pixels some method drew on, so that metrics are not diluted by empty screen.
 */
export function coverageMask(images: readonly RgbaImage[], background: readonly [number, number, number]): Uint8Array {
  if (images.length === 0) throw new Error('coverageMask needs at least one image');
  const first = images[0];
  const n = first.width * first.height;
  const mask = new Uint8Array(n);
  for (const img of images) {
    checkSameSize(first, img);
    const d = img.data;
    for (let p = 0; p < n; p++) {
      const o = p * 4;
      if (d[o] !== background[0] || d[o + 1] !== background[1] || d[o + 2] !== background[2]) mask[p] = 1;
    }
  }
  return mask;
}

/**
 * Heat-map colour for an error e = largest channel |difference| (0..255). The scale is built
 * so that the errors that matter at the thresholds above stand out on black:
 *   e = 0          black
 *   e = 1 .. 8     red, brightness 96 -> 255 (e = 2 is already (119, 0, 0))
 *   e = 8 .. 64    red -> yellow (green 0 -> 255)
 *   e = 64 .. 255  yellow -> white (blue 0 -> 255)
 */
export function heatColour(e: number): [number, number, number] {
  if (e <= 0) return [0, 0, 0];
  if (e <= 8) return [Math.round(96 + ((e - 1) * 159) / 7), 0, 0];
  if (e <= 64) return [255, Math.round(((e - 8) * 255) / 56), 0];
  return [255, 255, Math.round(((Math.min(e, 255) - 64) * 255) / 191)];
}

/** Per-pixel error image (see `heatColour` for the scale), opaque. */
export function errorHeatmap(reference: RgbaImage, test: RgbaImage): RgbaImage {
  checkSameSize(reference, test);
  const out = createImage(reference.width, reference.height);
  const a = reference.data, b = test.data, d = out.data;
  const lut = Array.from({ length: 256 }, (_, e) => heatColour(e));
  for (let o = 0; o < d.length; o += 4) {
    const e = Math.max(Math.abs(a[o] - b[o]), Math.abs(a[o + 1] - b[o + 1]), Math.abs(a[o + 2] - b[o + 2]));
    const c = lut[e];
    d[o] = c[0];
    d[o + 1] = c[1];
    d[o + 2] = c[2];
    d[o + 3] = 255;
  }
  return out;
}

/**
 * Marker colours of `errorOverlay`, by error: magenta (just over the threshold) through violet
 * to white. Magenta-violet with equal red and blue is a colour the position shading of a model
 * in its normalised box can only reach at one corner, and lit shading never (its colour is the
 * position colour scaled by one shade, plus a grey highlight), so a marker reads as a marker.
 */
export function overlayColour(e: number): [number, number, number] {
  if (e <= 16) return [255, 0, 255];
  if (e <= 64) return [255, Math.round(((e - 16) * 160) / 48), 255];
  return [255, 255, 255];
}

/**
 * The compare view's overlay: transparent (alpha 0) where the largest channel error is at most
 * `threshold`, an opaque marker (overlayColour) where it is larger, so the image under it stays
 * clean wherever the method agrees with the truth within the figure's threshold (2/255).
 */
export function errorOverlay(reference: RgbaImage, test: RgbaImage, threshold = 2): RgbaImage {
  checkSameSize(reference, test);
  const out = createImage(reference.width, reference.height);
  const a = reference.data, b = test.data, d = out.data;
  for (let o = 0; o < d.length; o += 4) {
    const e = Math.max(Math.abs(a[o] - b[o]), Math.abs(a[o + 1] - b[o + 1]), Math.abs(a[o + 2] - b[o + 2]));
    if (e <= threshold) {
      d[o] = d[o + 1] = d[o + 2] = d[o + 3] = 0;
      continue;
    }
    const c = overlayColour(e);
    d[o] = c[0];
    d[o + 1] = c[1];
    d[o + 2] = c[2];
    d[o + 3] = 255;
  }
  return out;
}

export interface StackOptions {
  /** Pixels between images; default 2. */
  gap?: number;
  /** RGB of the gap and of the space below shorter images; default white. */
  fill?: readonly [number, number, number];
}

/** Images side by side, top-aligned, separated by `gap` pixels (image strips for reports). */
export function hstackImages(images: readonly RgbaImage[], options: StackOptions = {}): RgbaImage {
  if (images.length === 0) throw new Error('hstackImages needs at least one image');
  const gap = options.gap ?? 2;
  const fill = options.fill ?? [255, 255, 255];
  const width = images.reduce((s, im) => s + im.width, 0) + gap * (images.length - 1);
  const height = Math.max(...images.map((im) => im.height));
  const out = createImage(width, height);
  const d = out.data;
  for (let o = 0; o < d.length; o += 4) {
    d[o] = fill[0];
    d[o + 1] = fill[1];
    d[o + 2] = fill[2];
    d[o + 3] = 255;
  }
  let x0 = 0;
  for (const im of images) {
    for (let y = 0; y < im.height; y++) {
      d.set(im.data.subarray(y * im.width * 4, (y + 1) * im.width * 4), (y * width + x0) * 4);
    }
    x0 += im.width + gap;
  }
  return out;
}
