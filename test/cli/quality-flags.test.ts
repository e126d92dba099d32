// `octosort quality` flags for issue 17's measurements: a list of views (edge-region orbits,
// where an outside order is drawn) and riskOutsideOrders per method spec, a scene option like
// prepare (the mesh is split before upload), so both variants run side by side.
import { describe, expect, it } from 'vitest';
import { parseQualityFlags } from '../../cli/quality';
import { parseMethodSpec } from '../../src/methods/method-spec';

describe('octosort quality flags', () => {
  it('take --views as N, inside:N or a list of views', () => {
    const base = ['--scene', 'teapot', '--out', '/tmp/unused'];
    expect(parseQualityFlags([...base, '--views', 'orbit:45,0,3.6;test:90']).views).toBe('orbit:45,0,3.6;test:90');
    expect(parseQualityFlags([...base, '--views', 'inside:4']).views).toBe('inside:4');
    expect(() => parseQualityFlags([...base, '--views', 'orbit:45,0'])).toThrow(/orbit:YAW,PITCH,DISTANCE/);
    expect(() => parseQualityFlags([...base, '--views', '0'])).toThrow(/is not N, inside:N or a list/);
  });

  it('take riskOutsideOrders out of a method spec, as prepare', () => {
    expect(parseMethodSpec('octosort:prepare=all/riskOutsideOrders=true/raster=retess')).toEqual({
      label: 'octosort:prepare=all/riskOutsideOrders=true/raster=retess', id: 'octosort', options: { raster: 'retess' }, prepare: 'all', riskOutsideOrders: true,
    });
    expect(parseMethodSpec('octosort:prepare=all')).not.toHaveProperty('riskOutsideOrders');
    expect(() => parseMethodSpec('octosort:riskOutsideOrders=yes')).toThrow(/riskOutsideOrders=yes is not true or false/);
  });
});
