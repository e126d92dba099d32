// The methods' render results of a quality run, kept so that runs which differ only in their
// truth (the same methods, scene, views and size) ask the browser for each method image once.
// A request renders the same pixels and counters every time in one page (the browser tests
// rely on it), so a reused result is the result that run would have rendered. Opt-in: the
// caller passes one instance to those runs (QualityOptions.methodRenders).
import { createHash } from 'node:crypto';
import type { RenderRequest, RenderResult } from '../app/render-api';

export class MethodRenders {
  private readonly results = new Map<string, RenderResult>();
  /** Renders asked of the browser (not reused) through this instance. */
  rendered = 0;

  async get(backend: string, req: RenderRequest, render: (req: RenderRequest) => Promise<RenderResult>): Promise<RenderResult> {
    // The whole request is the key; a model file's bytes enter as their hash, not as base64.
    const { file, ...rest } = req;
    const key = JSON.stringify([backend, rest, file ? [file.name, createHash('sha256').update(file.base64).digest('hex')] : null]);
    let r = this.results.get(key);
    if (!r) {
      r = await render(req);
      this.rendered++;
      this.results.set(key, r);
    }
    return r;
  }
}
