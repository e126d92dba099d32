// `quality --cpu-check` reuses a CPU reference image only for the same scene and view: a
// different matrix, size, alpha, background or file content renders again.
import { describe, expect, it } from 'vitest';
import { CpuReferenceImages, type CpuReferenceView } from '../../cli/cpu-reference';
import type { RgbaImage } from '../../src/core/image';
import type { Scene } from '../../src/core/scene';

const identity = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
const view: CpuReferenceView = { view: identity, projection: identity, width: 2, height: 1, alpha: 0.5, background: [0, 0, 0] };

describe('CpuReferenceImages', () => {
  it('renders each scene and view once, and again for anything that differs', () => {
    const refs = new CpuReferenceImages();
    let n = 0;
    const render = (): RgbaImage => ({ width: 2, height: 1, data: new Uint8Array(8).fill(++n) });
    const a = refs.image({ scene: 'default' }, view, render);
    expect(refs.image({ scene: 'default' }, { ...view, view: [...identity] }, render)).toBe(a); // same numbers, new array
    expect(refs.rendered).toBe(1);
    const moved = [...identity];
    moved[14] = -3;
    for (const v of [{ ...view, view: moved }, { ...view, projection: moved }, { ...view, alpha: 0.4 }, { ...view, width: 3 }, { ...view, background: [1, 1, 1] as const }]) {
      expect(refs.image({ scene: 'default' }, v, render)).not.toBe(a);
    }
    expect(refs.image({ scene: 'teapot' }, view, render)).not.toBe(a);
    // Files with the same name but other bytes are other scenes.
    const f1 = refs.image({ scene: 'm.obj', file: { name: 'm.obj', base64: 'AAAA' } }, view, render);
    expect(refs.image({ scene: 'm.obj', file: { name: 'm.obj', base64: 'AAAB' } }, view, render)).not.toBe(f1);
    expect(refs.image({ scene: 'm.obj', file: { name: 'm.obj', base64: 'AAAA' } }, view, render)).toBe(f1);
    expect(refs.rendered).toBe(9);
    expect(n).toBe(9);
  });

  it('loads a scene once; a failed load is tried again', async () => {
    const refs = new CpuReferenceImages();
    let loads = 0;
    const scene = { objects: [] } as unknown as Scene;
    const ok = () => { loads++; return Promise.resolve(scene); };
    expect(await refs.scene({ scene: 'default' }, ok)).toBe(scene);
    expect(await refs.scene({ scene: 'default' }, ok)).toBe(scene);
    expect(loads).toBe(1);
    await expect(refs.scene({ scene: 'bad' }, () => Promise.reject(new Error('broken')))).rejects.toThrow('broken');
    expect(await refs.scene({ scene: 'bad' }, ok)).toBe(scene);
    expect(loads).toBe(2);
  });
});
