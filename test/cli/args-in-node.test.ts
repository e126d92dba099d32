// The CLI rejects a bad argument in Node, before it starts a dev server and Chromium
// (test/browser/cli.browser.test.ts runs the same cases through the real CLI): these checks
// must throw the UsageError themselves, and the CLI's copy of the method ids must stay the
// registries' (else a new method would be refused before the page could accept it).
import { existsSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { UsageError } from '../../cli/args';
import { checkMethodId, WEBGL_METHOD_IDS, WEBGPU_METHOD_IDS } from '../../cli/method-ids';
import { parseBenchFlags } from '../../cli/bench';
import { parseQualityFlags } from '../../cli/quality';
import { parseRenderFlags } from '../../cli/render';
import { methodIds } from '../../src/methods/registry';
import '../../src/methods/all';
import { WEBGPU_METHODS } from '../../src/webgpu/registry';

function usageError(f: () => unknown): UsageError {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(UsageError);
    return e as UsageError;
  }
  throw new Error('expected a UsageError');
}

describe('CLI argument checks in Node', () => {
  it("know the registries' method ids, in their order", () => {
    expect([...WEBGL_METHOD_IDS]).toEqual(methodIds());
    expect([...WEBGPU_METHOD_IDS]).toEqual(WEBGPU_METHODS.map((m) => m.id));
  });

  it('render: an unknown method, a missing file and a bad view throw the one-line UsageError', () => {
    const out = join(mkdtempSync(join(tmpdir(), 'octosort-args-')), 'x.png');
    expect(usageError(() => parseRenderFlags(['--method', 'nope', '--out', out])).message).toBe(`unknown method 'nope' (known: ${methodIds().join(', ')})`);
    expect(usageError(() => parseRenderFlags(['--method', 'dualpeel', '--backend', 'webgpu', '--out', out])).message).toMatch(/^unknown WebGPU method 'dualpeel' \(known: none, octosort, gpusort, abuffer\)$/);
    expect(usageError(() => parseRenderFlags(['--scene', join(tmpdir(), 'octosort-missing-dir', 'missing.obj'), '--out', out])).message).toMatch(/no such file/);
    expect(usageError(() => parseRenderFlags(['--view', 'sideways', '--out', out])).message).toMatch(/^--view/);
    expect(usageError(() => parseRenderFlags(['--size', '0x5', '--out', out])).message).toMatch(/--size/);
    for (const e of [usageError(() => parseRenderFlags(['--method', 'nope', '--out', out]))]) expect(e.message.split('\n')).toHaveLength(1);
    // The valid case parses (and the spec's options reach the request).
    expect(parseRenderFlags(['--method', 'octosort:scope=scene', '--out', out]).req).toMatchObject({ method: 'octosort', methodOptions: { scope: 'scene' } });
    expect(parseRenderFlags(['--method', 'gpusort', '--backend', 'webgpu', '--out', out]).backend).toBe('webgpu');
    expect(existsSync(out)).toBe(false);
  });

  it('quality: unknown method or truth ids throw on their backend', () => {
    const base = ['--scene', 'teapot', '--out', '/tmp/unused'];
    expect(usageError(() => parseQualityFlags([...base, '--methods', 'none,sorrt'])).message).toMatch(/^unknown method 'sorrt' \(known: /);
    expect(usageError(() => parseQualityFlags([...base, '--truth', 'webgpu:peel'])).message).toMatch(/^unknown WebGPU method 'peel'/);
    expect(usageError(() => parseQualityFlags([...base, '--backend', 'webgpu', '--methods', 'none,wboit'])).message).toMatch(/^unknown WebGPU method 'wboit'/);
    expect(parseQualityFlags([...base, '--backend', 'webgpu', '--truth', 'webgpu:abuffer']).methods.map((m) => m.id)).toEqual(['none', 'octosort', 'gpusort', 'abuffer']);
    expect(() => checkMethodId('peel', 'webgl')).not.toThrow();
    // The CPU reference draws position shading only: said before a browser starts.
    expect(usageError(() => parseQualityFlags([...base, '--cpu-check', '--shading', 'lit'])).message).toBe('--cpu-check needs --shading position');
    expect(parseQualityFlags([...base, '--cpu-check']).cpuCheck).toBe(true);
  });

  it('bench: unknown method ids throw on their backend; three.js labels are not WebGL ids', () => {
    const base = ['--out', '/tmp/unused'];
    expect(usageError(() => parseBenchFlags([...base, '--methods', 'sort,octosrot:scope=scene'])).message).toMatch(/^unknown method 'octosrot' \(known: /);
    expect(usageError(() => parseBenchFlags([...base, '--backend', 'webgpu', '--methods', 'gpusort:batch=on,mcfo'])).message).toMatch(/^unknown WebGPU method 'mcfo'/);
    expect(usageError(() => parseBenchFlags([...base, '--methods', 'dualpeel:passes'])).message).toMatch(/is not KEY=VALUE/);
    expect(parseBenchFlags(base).config.methods).toEqual(['none', 'sort', 'wboit', 'mcfo', 'octosort', 'dualpeel']);
    expect(parseBenchFlags([...base, '--backend', 'webgpu']).config.methods.length).toBeGreaterThan(1);
    expect(parseBenchFlags([...base, '--backend', 'three']).config.methods[0]).toBe('three:single');
  });
});
