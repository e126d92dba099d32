// `octosort render --method` takes a method spec, as the benchmark does (issue 15: octosort:scope=scene).
import { describe, expect, it } from 'vitest';
import { renderRequestFromFlags } from '../../cli/render';

describe('octosort render flags', () => {
  it('splits a method spec into the id and its options; --option adds and overrides', () => {
    const r = renderRequestFromFlags({ method: 'octosort:scope=scene/leafTriangles=2048', option: ['leafTriangles=4096', 'clip=discard'] });
    expect(r.method).toBe('octosort');
    expect(r.methodOptions).toEqual({ scope: 'scene', leafTriangles: 4096, clip: 'discard' });
    expect(renderRequestFromFlags({ method: 'sort:prepare=all' })).toMatchObject({ method: 'sort', prepare: 'all', methodOptions: {} });
    expect(renderRequestFromFlags({})).toMatchObject({ method: 'none', methodOptions: {} });
  });
});
