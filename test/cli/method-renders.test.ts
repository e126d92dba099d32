// `quality` reuses a method's render only for the very same request on the same backend.
import { describe, expect, it } from 'vitest';
import type { RenderRequest, RenderResult } from '../../app/render-api';
import { MethodRenders } from '../../cli/method-renders';

const req: RenderRequest = { method: 'sort', scene: 'default', view: { kind: 'test', frame: 0 }, width: 4, height: 4, alpha: 0.5, background: 'dark', shading: 'position', methodOptions: {} } as RenderRequest;

describe('MethodRenders', () => {
  it('renders each request once per backend; any other field or file content renders again', async () => {
    const renders = new MethodRenders();
    let n = 0;
    const render = async (r: RenderRequest) => ({ pixels: `${++n}:${r.method}` }) as unknown as RenderResult;
    const a = await renders.get('webgl', req, render);
    expect(await renders.get('webgl', { ...req }, render)).toBe(a);
    for (const other of [{ ...req, method: 'none' }, { ...req, alpha: 0.4 }, { ...req, view: { kind: 'test', frame: 60 } }, { ...req, methodOptions: { x: 1 } }, { ...req, prepare: 'all' }]) {
      expect(await renders.get('webgl', other as RenderRequest, render)).not.toBe(a);
    }
    expect(await renders.get('webgpu', req, render)).not.toBe(a);
    const f1 = await renders.get('webgl', { ...req, file: { name: 'm.obj', base64: 'AAAA' } }, render);
    expect(await renders.get('webgl', { ...req, file: { name: 'm.obj', base64: 'AAAB' } }, render)).not.toBe(f1);
    expect(await renders.get('webgl', { ...req, file: { name: 'm.obj', base64: 'AAAA' } }, render)).toBe(f1);
    expect(renders.rendered).toBe(9);
    expect(n).toBe(9);
  });
});
