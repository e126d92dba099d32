// The API reference (docs/api, TypeDoc) covers every run-time export of every entry point: an
// export added without `npm run docs` fails here. (Type-only exports are checked by the
// consumer test's type check.)
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
import * as core from '../../src/index';
import * as webgl from '../../src/webgl/index';
import * as io from '../../src/io/index';
import * as three from '../../src/three/index';
import * as webgpu from '../../src/webgpu/index';

const root = resolve(__dirname, '../..');
const pages: Array<[string, Record<string, unknown>]> = [
  ['octosort', core],
  ['octosort_webgl', webgl],
  ['octosort_io', io],
  ['octosort_three', three],
  ['octosort_webgpu', webgpu],
];

describe('docs/api', () => {
  for (const [page, module] of pages) {
    it(`documents every export of ${page.replace('_', '/')}`, () => {
      const html = readFileSync(resolve(root, `docs/api/modules/${page}.html`), 'utf8');
      const names = Object.keys(module);
      expect(names.length).toBeGreaterThanOrEqual(3);
      const missing = names.filter((n) => !html.includes(`>${n}<`) && !html.includes(`#${n.toLowerCase()}`));
      expect(missing).toEqual([]);
    });
  }

  it('is linked from the README', () => {
    expect(readFileSync(resolve(root, 'README.md'), 'utf8')).toContain('(docs/api/index.html)');
  });
});
