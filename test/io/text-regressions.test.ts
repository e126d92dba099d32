// Text formats: a message quotes at most a short prefix of a bad token (a 10^6-digit OBJ number
// once produced a million-character message), and a type name like 'toString' is no PLY type.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { loadModelFile } from '../../src/io/load';
import { expectLoadError, text } from './helpers';

const fixture = (path: string): Uint8Array => readFileSync(new URL(`../fixtures/${path}`, import.meta.url));
const MAX_MESSAGE = 300;

describe('text loaders keep messages short', () => {
  it('a 10^6-digit OBJ coordinate is quoted by its first 40 characters and its length', async () => {
    const obj = `v 0 0 0\nv 1 0 0\nv 0 1 ${'7'.repeat(1e6)}\nf 1 2 3\n`;
    const e = await expectLoadError(loadModelFile('big.obj', text(obj)),
      `big.obj: line 3: vertex 3 has an invalid z coordinate '${'7'.repeat(40)}...' (1000000 characters)`);
    expect(e.message.length).toBeLessThanOrEqual(MAX_MESSAGE);
  });

  it.each([
    ['obj/long-number.obj', `line 3: vertex 3 has an invalid z coordinate '${'9'.repeat(40)}...' (400 characters)`],
    ['stl/long-token.stl', `line 6: vertex has an invalid z coordinate '${'e'.repeat(40)}...' (500 characters)`],
    ['ply/long-token.ply', `line 12: '${'1x'.repeat(20)}...' (600 characters) is not a valid float32`],
    ['ply/tostring-type.ply', "PLY header line 4: bad property 'property toString x'"],
  ])('%s', async (path, detail) => {
    const name = path.split('/')[1];
    const e = await expectLoadError(loadModelFile(name, fixture(path)), `${name}: ${detail}`);
    expect(e.message.length).toBeLessThanOrEqual(MAX_MESSAGE);
  });

  it('a PLY element with a thousand properties lists a few of them', async () => {
    const props = Array.from({ length: 1000 }, (_, i) => `property float p${i}`).join('\n');
    const ply = `ply\nformat ascii 1.0\nelement vertex 1\n${props}\nend_header\n${'0 '.repeat(1000)}\n`;
    const e = await expectLoadError(loadModelFile('wide.ply', text(ply)),
      "wide.ply: element 'vertex' has no 'x' property (has: 'p0', 'p1', 'p2', 'p3', 'p4', 'p5', 'p6', 'p7', ... (1000 in all))");
    expect(e.message.length).toBeLessThanOrEqual(MAX_MESSAGE);
  });
});
