// Every method shades a fragment identically (src/gl/shaders/shade-fragment.glsl): the same
// mesh in `lit` shading gives the same pixels under every method where the order is not in
// question. The case that used to differ: lit shading's specular term is added unpremultiplied,
// so on a highlight rgb exceeds 1; RGBA8 targets clamp each fragment to 1 before blending,
// float targets (peel's layers, dualpeel's accumulations) did not, so a layer blended over a
// highlight came out brighter in the ground truth (up to 38/255 here; 0.29% of a lit
// character's pixels over 2/255 in the demo's compare view).
import { vec3 } from 'gl-matrix';
import { describe, expect, it } from 'vitest';
import type { RenderRequest } from '../../app/render-api';
import { decodePixels, useRenderPage } from '../support/browser';

const { session } = useRenderPage();
const SIZE = 96;
const METHODS = ['none', 'sort', 'mcfo', 'octosort', 'peel', 'dualpeel'] as const;

/** A quad whose normal is the half vector of the light and the view: specular 0.5 everywhere on it. */
function highlightQuad(scale: number, offset: number[]): number[] {
  const light = vec3.normalize(vec3.create(), [-1, 3, 1]);
  const n = vec3.normalize(vec3.create(), vec3.add(vec3.create(), light, [0, 0, 1]));
  const u = vec3.normalize(vec3.create(), vec3.cross(vec3.create(), n, [1, 0, 0]));
  const v = vec3.cross(vec3.create(), n, u);
  const corner = (su: number, sv: number) => [0, 1, 2].map((i) => scale * (su * u[i] + sv * v[i]) + offset[i]);
  return [...corner(-1, -1), ...corner(1, -1), ...corner(1, 1), ...corner(-1, 1)];
}

/** The highlight quad at the back and, nearer the camera (+z), a smaller quad facing the camera. */
function layers(count: 1 | 2): NonNullable<RenderRequest['inline']> {
  const back = highlightQuad(1.5, [0.3, 0.4, -0.5]);
  const front = [-1, -1, 1.2, 1.2, -1, 1.2, 1.2, 1.2, 1.2, -1, 1.2, 1.2];
  const positions = count === 1 ? back : [...back, ...front];
  const indices = count === 1 ? [0, 1, 2, 0, 2, 3] : [0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7];
  // Stored back to front, so even `none` draws the exact order.
  return { radius: 4, models: [{ name: `layers-${count}`, positions, indices }] };
}

async function shoot(method: string, inline: NonNullable<RenderRequest['inline']>, alpha: number): Promise<Uint8Array> {
  const r = await session().render({ method, scene: 'inline', inline, view: { kind: 'orbit', yaw: 0, pitch: 0, distance: 6 }, width: SIZE, height: SIZE, alpha, background: 'dark', shading: 'lit' });
  return decodePixels(r.pixels);
}

function maxDiff(a: Uint8Array, b: Uint8Array): number {
  let m = 0;
  for (let i = 0; i < a.length; i += 4) for (let k = 0; k < 3; k++) m = Math.max(m, Math.abs(a[i + k] - b[i + k]));
  return m;
}

describe('lit shading is the same in every method', () => {
  for (const alpha of [0.8, 1]) {
    it(`one layer with a highlight: every method gives none's pixels (alpha ${alpha})`, async () => {
      const inline = layers(1);
      const none = await shoot('none', inline, alpha);
      let saturated = 0;
      for (let i = 0; i < none.length; i += 4) if (none[i] === 255 || none[i + 1] === 255 || none[i + 2] === 255) saturated++;
      expect(saturated).toBeGreaterThan(100); // the highlight really exceeds 1 somewhere
      for (const m of [...METHODS, 'wboit']) expect(maxDiff(await shoot(m, inline, alpha), none), m).toBeLessThanOrEqual(1);
      expect(session().errors).toEqual([]);
    });

    it(`a layer over a highlight: every ordered method and the ground truth give none's pixels (alpha ${alpha})`, async () => {
      const inline = layers(2);
      const none = await shoot('none', inline, alpha);
      for (const m of METHODS) expect(maxDiff(await shoot(m, inline, alpha), none), m).toBeLessThanOrEqual(1);
      expect(session().errors).toEqual([]);
    });
  }
});
