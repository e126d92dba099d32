import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { vec4 } from 'gl-matrix';
import { describe, expect, it } from 'vitest';
import type { RenderInfo } from '../../app/render-api';
import { readPng } from '../../src/io/png';
import { PROJECT_ROOT } from '../../cli/server';
import { DEV_SERVER_URL_ENV } from '../../cli/headless';

const run = promisify(execFile);
const cli = join(PROJECT_ROOT, 'bin', 'octosort.js');
const dir = mkdtempSync(join(tmpdir(), 'octosort-cli-'));
// The CLI as a user runs it: its own dev server, not the test run's shared one.
const env = { ...process.env };
delete env[DEV_SERVER_URL_ENV];

async function octosort(args: string[]): Promise<{ code: number; stdout: string; stderr: string }> {
  try {
    const { stdout, stderr } = await run(process.execPath, [cli, ...args], { cwd: PROJECT_ROOT, env, timeout: 150_000 });
    return { code: 0, stdout, stderr };
  } catch (e) {
    const err = e as { code?: number; stdout?: string; stderr?: string };
    return { code: typeof err.code === 'number' ? err.code : 1, stdout: err.stdout ?? '', stderr: err.stderr ?? '' };
  }
}

describe('octosort render', () => {
  it('writes a PNG and a JSON whose matrices reproduce the projection of a known vertex', async () => {
    // One triangle in source units far from the origin: the JSON's normalisation must map it.
    const obj = join(dir, 'tri.obj');
    writeFileSync(obj, 'v 10 10 10\nv 14 10 10\nv 10 13 12\nf 1 2 3\n');
    const out = join(dir, 'tri.png');
    const r = await octosort(['render', '--method', 'none', '--scene', obj, '--view', 'orbit:20,10,4', '--size', '101x77', '--alpha', '1', '--shading', 'position', '--out', out]);
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const info = JSON.parse(readFileSync(join(dir, 'tri.json'), 'utf8')) as RenderInfo;
    const png = readPng(out);
    expect([png.width, png.height]).toEqual([101, 77]);
    expect(info.size).toEqual([101, 77]);
    expect(info.viewMatrix).toHaveLength(16);
    expect(info.projectionMatrix).toHaveLength(16);
    const o = info.objects[0];
    expect(o.source).toBe('tri.obj');
    // The centroid (a point strictly inside the triangle) in source units -> model -> world -> clip -> pixel.
    const src = [12 + 2 / 3, 11, 10 + 2 / 3];
    const model = src.map((v, i) => (v + o.normalisation.offset[i]) * o.normalisation.scale);
    const p = vec4.fromValues(model[0], model[1], model[2], 1);
    for (const m of [o.modelMatrix, info.viewMatrix, info.projectionMatrix]) vec4.transformMat4(p, p, new Float32Array(m));
    const x = Math.floor(((p[0] / p[3]) * 0.5 + 0.5) * 101);
    const y = Math.floor((1 - ((p[1] / p[3]) * 0.5 + 0.5)) * 77);
    const at = (px: number, py: number) => [...png.data.subarray((py * 101 + px) * 4, (py * 101 + px) * 4 + 3)];
    // position shading at alpha 1 is the model-space colour: compare with the vertex colour formula.
    const expected = model.map((v) => Math.round(Math.min(1, Math.max(0, v * 0.5 + 0.5)) * 255));
    const got = at(x, y);
    for (let c = 0; c < 3; c++) expect(Math.abs(got[c] - expected[c])).toBeLessThanOrEqual(6);
    expect(at(0, 0)).toEqual([0, 0, 0]);
    expect(info.counters).toMatchObject({ passes: 1, drawCalls: 1, triangles: 1 });
  });

  it('exits non-zero with one clear line for an unknown method, a missing file and a bad view', async () => {
    const out = join(dir, 'x.png');
    for (const [args, pattern] of [
      [['--method', 'nope'], /unknown method 'nope'/],
      [['--scene', join(dir, 'missing.obj')], /no such file/],
      [['--view', 'sideways'], /--view/],
    ] as const) {
      const r = await octosort(['render', ...args, '--out', out]);
      expect(r.code).not.toBe(0);
      const lines = r.stderr.trim().split('\n');
      expect(lines).toHaveLength(1);
      expect(lines[0]).toMatch(pattern);
    }
    expect(existsSync(out)).toBe(false);
  });

  it('reports a malformed model file with the file name', async () => {
    const bad = join(dir, 'bad.stl');
    writeFileSync(bad, Buffer.alloc(84 + 10)); // binary STL header claiming 0 triangles plus junk
    const r = await octosort(['render', '--scene', bad, '--out', join(dir, 'bad.png')]);
    expect(r.code).not.toBe(0);
    expect(r.stderr).toMatch(/bad\.stl/);
  });
});
