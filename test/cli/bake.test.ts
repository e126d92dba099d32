// `octosort bake` end to end in Node: a file in, a baked GLB out that loads with its orders.
import { mkdtempSync, readFileSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it, vi } from 'vitest';
import { main } from '../../cli/main';
import { loadModelFile } from '../../src/io/load';
import { crossingGridsObj, layersObj, splitGlb } from '../io/baked-helpers';

const dir = mkdtempSync(join(tmpdir(), 'octosort-bake-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('octosort bake', () => {
  it('bakes an OBJ with the given options', async () => {
    const input = join(dir, 'grids.obj'), output = join(dir, 'out', 'grids.glb');
    writeFileSync(input, crossingGridsObj());
    const log = vi.spyOn(console, 'log').mockImplementation(() => {});
    const warn = vi.spyOn(console, 'warn').mockImplementation(() => {}); // the split's warnings, if any
    const code = await main(['bake', input, output, '--prepare', 'intersections', '--outside', 'off', '--compress', 'meshopt']);
    expect(log.mock.calls.map((c) => String(c[0])).join('\n')).toMatch(/^wrote .*grids\.glb: \d+ bytes/);
    log.mockRestore();
    warn.mockRestore();
    expect(code).toBe(0);
    const glb = new Uint8Array(readFileSync(output));
    const { json } = splitGlb(glb);
    expect(json.extensionsRequired).toEqual(['EXT_meshopt_compression']);
    expect(json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders.outside).toBeUndefined();
    const notices: string[] = [];
    const model = await loadModelFile('grids.glb', glb, { onNotice: (m) => notices.push(m) });
    expect(notices).toEqual([]);
    expect(model.fixedOrders).toBeDefined();
    // intersections split the crossing grids: more triangles than the OBJ's 288 + 288.
    expect(model.mesh.indices.length / 3).toBeGreaterThan(576);
  });

  it('--orders repaired stores repaired orders (all 26, flagged) that load back as repaired', async () => {
    const input = join(dir, 'layers.obj'), output = join(dir, 'layers.glb');
    writeFileSync(input, layersObj(3, 0.15));
    const log = vi.spyOn(console, 'log').mockImplementation(() => {});
    const code = await main(['bake', input, output, '--orders', 'repaired']);
    const printed = log.mock.calls.map((c) => String(c[0])).join('\n');
    log.mockRestore();
    expect(code).toBe(0);
    expect(printed).toMatch(/orders=repaired \(1 primitive\(s\) stored unmirrored\)/);
    const glb = new Uint8Array(readFileSync(output));
    const ext = splitGlb(glb).json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders as { repaired?: boolean; octants: number[]; outside: number[] };
    expect([ext.repaired, ext.octants.length, ext.outside.length]).toEqual([true, 8, 18]);
    const notices: string[] = [];
    const model = await loadModelFile('layers.glb', glb, { onNotice: (m) => notices.push(m) });
    expect(notices).toEqual([]);
    expect(model.fixedOrders?.repaired).toBe(true);
    const err = vi.spyOn(console, 'error').mockImplementation(() => {});
    expect(await main(['bake', input, join(dir, 'bad.glb'), '--orders', 'sorted'])).toBe(2);
    const messages = err.mock.calls.map((c) => String(c[0]));
    err.mockRestore();
    expect(messages[0]).toMatch(/--orders 'sorted' must be one of key, repaired/);
  });

  it('refuses bad arguments with a usage error (exit 2) and writes nothing', async () => {
    const err = vi.spyOn(console, 'error').mockImplementation(() => {});
    expect(await main(['bake', join(dir, 'grids.obj'), join(dir, 'x.png')])).toBe(2);
    expect(await main(['bake', join(dir, 'grids.obj'), join(dir, 'y.glb'), '--compress', 'zip'])).toBe(2);
    expect(await main(['bake', join(dir, 'missing.obj'), join(dir, 'z.glb')])).toBe(2);
    const messages = err.mock.calls.map((c) => String(c[0]));
    err.mockRestore();
    expect(messages[0]).toMatch(/the output must end in \.glb/);
    expect(messages[1]).toMatch(/--compress 'zip' must be one of none, meshopt/);
    expect(messages[2]).toMatch(/missing\.obj: no such file/);
    expect(existsSync(join(dir, 'y.glb'))).toBe(false);
  });
});
