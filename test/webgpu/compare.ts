import { expect } from 'vitest';
import type { RenderResult } from '../../app/render-api';
import { decodePixels } from '../support/browser';

export interface PixelAgreement {
  pixels: number;
  /** Pixels whose every channel is within `tolerance` (of 255). */
  within: number;
  /** Pixels that are not the background in either image. */
  covered: number;
  coveredWithin: number;
  maxDiff: number;
}

/** Per-pixel agreement of two renders of the same request (RGB channels). */
export function agreement(a: RenderResult, b: RenderResult, tolerance = 1): PixelAgreement {
  const pa = decodePixels(a.pixels), pb = decodePixels(b.pixels);
  expect(pa.length).toBe(pb.length);
  const bg = a.info.background.map((c) => Math.round(c * 255));
  let within = 0, covered = 0, coveredWithin = 0, maxDiff = 0;
  for (let i = 0; i < pa.length; i += 4) {
    let d = 0;
    for (let k = 0; k < 3; k++) d = Math.max(d, Math.abs(pa[i + k] - pb[i + k]));
    maxDiff = Math.max(maxDiff, d);
    const ok = d <= tolerance;
    if (ok) within++;
    const isCovered = [0, 1, 2].some((k) => pa[i + k] !== bg[k] || pb[i + k] !== bg[k]);
    if (isCovered) {
      covered++;
      if (ok) coveredWithin++;
    }
  }
  return { pixels: pa.length / 4, within, covered, coveredWithin, maxDiff };
}
