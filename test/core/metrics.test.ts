import { describe, expect, it } from 'vitest';
import { createImage, type RgbaImage } from '../../src/core/image';
import { compareImages, coverageMask, errorHeatmap, errorOverlay, heatColour, hstackImages } from '../../src/core/metrics';

function solid(w: number, h: number, rgb: [number, number, number]): RgbaImage {
  const img = createImage(w, h);
  for (let p = 0; p < w * h; p++) img.data.set([...rgb, 255], p * 4);
  return img;
}

function copy(img: RgbaImage): RgbaImage {
  return { width: img.width, height: img.height, data: img.data.slice() };
}

function px(img: RgbaImage, x: number, y: number): number[] {
  const o = (y * img.width + x) * 4;
  return Array.from(img.data.subarray(o, o + 4));
}

describe('compareImages', () => {
  const ref = solid(10, 10, [100, 150, 200]);

  it('reports identical images as equal', () => {
    expect(compareImages(ref, copy(ref))).toEqual({ mae: 0, psnr: Infinity, pctOver2: 0, pctOver8: 0, maxError: 0, pixels: 100 });
  });

  it('one pixel off by 3 in one channel', () => {
    const t = copy(ref);
    t.data[(4 * 10 + 7) * 4 + 1] += 3;
    const e = compareImages(ref, t);
    expect(e.pixels).toBe(100);
    expect(e.pctOver2).toBe(1); // 100 * 1 / 100
    expect(e.pctOver8).toBe(0);
    expect(e.maxError).toBe(3);
    expect(e.mae).toBeCloseTo(3 / 300, 12);
    // MSE = 9 / 300 = 0.03; PSNR = 10 log10(65025 / 0.03) = 63.3592...
    expect(e.psnr).toBeCloseTo(10 * Math.log10(65025 / 0.03), 10);
    expect(e.psnr).toBeCloseTo(63.3592, 3);
  });

  it('counts a pixel by its largest channel, and thresholds are strict (> 2, > 8)', () => {
    const t = copy(ref);
    t.data[0] -= 2; // pixel 0: max 2, not over 2
    t.data[4] += 8; t.data[5] -= 1; // pixel 1: max 8: over 2, not over 8
    t.data[8 + 2] += 9; // pixel 2: max 9: over both
    const e = compareImages(ref, t);
    expect(e.pctOver2).toBe(2);
    expect(e.pctOver8).toBe(1);
    expect(e.maxError).toBe(9);
    expect(e.mae).toBeCloseTo((2 + 8 + 1 + 9) / 300, 12);
  });

  it('ignores alpha', () => {
    const t = copy(ref);
    t.data[3] = 0;
    expect(compareImages(ref, t).maxError).toBe(0);
  });

  it('counts only masked pixels', () => {
    const t = copy(ref);
    t.data[(3 * 10 + 3) * 4] += 20; // pixel 33 off by 20
    t.data[(9 * 10 + 9) * 4] += 50; // pixel 99 off by 50, masked out
    const mask = new Uint8Array(100);
    for (let p = 30; p < 40; p++) mask[p] = 1;
    const e = compareImages(ref, t, mask);
    expect(e.pixels).toBe(10);
    expect(e.pctOver8).toBe(10);
    expect(e.maxError).toBe(20);
    expect(e.mae).toBeCloseTo(20 / 30, 12);
    expect(compareImages(ref, t, new Uint8Array(100))).toMatchObject({ pixels: 0, mae: 0, psnr: Infinity });
  });

  it('rejects size mismatches', () => {
    expect(() => compareImages(ref, solid(10, 9, [0, 0, 0]))).toThrow(/sizes differ/);
    expect(() => compareImages(ref, ref, new Uint8Array(5))).toThrow(/mask/);
  });
});

describe('coverageMask', () => {
  it('marks pixels where any image differs from the background', () => {
    const bg: [number, number, number] = [10, 20, 30];
    const a = solid(4, 2, bg), b = solid(4, 2, bg);
    a.data.set([10, 20, 31], 1 * 4); // pixel 1, blue differs
    b.data.set([0, 20, 30], 6 * 4); // pixel 6
    a.data[7 * 4 + 3] = 0; // alpha alone does not count
    expect(Array.from(coverageMask([a, b], bg))).toEqual([0, 1, 0, 0, 0, 0, 1, 0]);
  });
});

describe('errorHeatmap', () => {
  it('is black where equal and clearly visible from 2/255', () => {
    const ref = solid(3, 1, [100, 100, 100]);
    const t = copy(ref);
    t.data[4 + 2] = 102; // pixel 1: error 2
    t.data[8] = 0; // pixel 2: error 100
    const h = errorHeatmap(ref, t);
    expect(px(h, 0, 0)).toEqual([0, 0, 0, 255]);
    expect(px(h, 1, 0)).toEqual([119, 0, 0, 255]);
    expect(px(h, 2, 0)).toEqual([...heatColour(100), 255]);
  });

  it('ramps monotonically black -> red -> yellow -> white', () => {
    expect(heatColour(1)).toEqual([96, 0, 0]);
    expect(heatColour(8)).toEqual([255, 0, 0]);
    expect(heatColour(64)).toEqual([255, 255, 0]);
    expect(heatColour(255)).toEqual([255, 255, 255]);
    let prev = -1;
    for (let e = 0; e <= 255; e++) {
      const s = heatColour(e).reduce((a, b) => a + b, 0);
      expect(s).toBeGreaterThan(prev);
      prev = s;
    }
  });
});

describe('hstackImages', () => {
  it('places images side by side with a 2-pixel gap, top-aligned', () => {
    const a = solid(2, 3, [1, 2, 3]), b = solid(3, 1, [4, 5, 6]);
    const s = hstackImages([a, b]);
    expect([s.width, s.height]).toEqual([2 + 2 + 3, 3]);
    expect(px(s, 1, 2)).toEqual([1, 2, 3, 255]);
    expect(px(s, 2, 0)).toEqual([255, 255, 255, 255]); // gap
    expect(px(s, 3, 1)).toEqual([255, 255, 255, 255]);
    expect(px(s, 4, 0)).toEqual([4, 5, 6, 255]);
    expect(px(s, 6, 0)).toEqual([4, 5, 6, 255]);
    expect(px(s, 4, 1)).toEqual([255, 255, 255, 255]); // below the shorter image
    const g = hstackImages([a, b], { gap: 0, fill: [0, 0, 0] });
    expect(g.width).toBe(5);
    expect(px(g, 2, 0)).toEqual([4, 5, 6, 255]);
  });
});

describe('errorOverlay (the compare view\'s heat map)', () => {
  it('is transparent up to the threshold and an opaque marker above it', () => {
    const ref = createImage(4, 1), test = createImage(4, 1);
    ref.data.set([10, 10, 10, 255, 10, 10, 10, 255, 10, 10, 10, 255, 10, 10, 10, 255]);
    test.data.set([10, 10, 10, 255, 12, 9, 10, 255, 13, 10, 10, 255, 200, 10, 10, 255]);
    const o = errorOverlay(ref, test, 2);
    expect(Array.from(o.data.subarray(0, 8))).toEqual([0, 0, 0, 0, 0, 0, 0, 0]);
    expect(Array.from(o.data.subarray(8, 12))).toEqual([255, 0, 255, 255]);
    expect(Array.from(o.data.subarray(12, 16))).toEqual([255, 255, 255, 255]);
  });
});
