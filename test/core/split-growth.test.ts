// Triangle growth of the preprocessing (mode 'all', default long-edge factor) on the meshes
// the quality results use: the default scene's four models, the CAD parts and the Stanford
// bunny from ../shared/models (beside the checkout; those cases are skipped, with a message,
// when the folder is absent). Growth is deterministic, so it is asserted; time is not.
import { existsSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import type { Model } from '../../src/core/mesh';
import { DEFAULT_LONG_EDGE_FACTOR, prepareForOrdering } from '../../src/core/prepared-model';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { prepareMesh, totalArea } from '../../src/core/split/index';
import { loadModelFile } from '../../src/io/load';
import { loadSuzanne } from '../../src/io/suzanne';

const SHARED = new URL('../../../shared/models/', import.meta.url);

async function shared(file: string): Promise<Model> {
  const url = new URL(file, SHARED);
  return loadModelFile(file, readFileSync(url));
}

const haveShared = existsSync(new URL('fandisk.obj', SHARED));
if (!haveShared) console.warn('[split-growth] ../shared/models is absent: the CAD parts and the Stanford bunny are skipped');

interface Case {
  name: string;
  load: () => Promise<Model>;
  /** The mesh has no intersecting pair and no long edge: it must come back as the same object. */
  clean: boolean;
  needsShared?: boolean;
}

const CASES: Case[] = [
  { name: 'sphere', load: async () => generateBuiltin('sphere'), clean: true },
  { name: 'sponge', load: async () => generateBuiltin('sponge'), clean: true },
  { name: 'teapot', load: async () => generateBuiltin('teapot'), clean: false },
  { name: 'suzanne', load: loadSuzanne, clean: false },
  { name: 'fandisk', load: () => shared('fandisk.obj'), clean: true, needsShared: true },
  { name: 'rocker-arm', load: () => shared('rocker-arm.obj'), clean: false, needsShared: true },
  { name: 'stanford-bunny', load: () => shared('stanford-bunny.obj'), clean: true, needsShared: true },
];

describe('preprocessing growth (mode all, default k)', () => {
  it('the library default long-edge factor is the measured one', () => {
    expect(DEFAULT_LONG_EDGE_FACTOR).toBe(4);
    const m = generateBuiltin('sponge-flat');
    const viaModel = prepareForOrdering(m, 'all');
    const viaMesh = prepareMesh(m.mesh, { mode: 'all' });
    expect(viaModel.split?.longLimit).toBeCloseTo(4 * viaModel.split!.medianEdge, 12);
    expect(viaModel.split?.trianglesOut).toBe(viaMesh.report.trianglesOut);
  });

  for (const c of CASES) {
    it.skipIf(c.needsShared && !haveShared)(`${c.name}: growth under 2.5x, same area, no failed cut`, async () => {
      const model = await c.load();
      const { mesh, report } = prepareMesh(model.mesh, { mode: 'all' });
      const growth = report.trianglesOut / report.trianglesIn;
      console.log(`[split-growth] ${c.name}: ${report.trianglesIn} -> ${report.trianglesOut} (x${growth.toFixed(3)}), ` +
        `${report.longSplit} long-split, ${report.intersectingPairs} intersecting pairs, ${report.coplanarPairs} coplanar, ` +
        `${report.closeSplit} close-layer split in ${report.closeRounds} rounds (${report.closeMs.toFixed(0)} ms)`);
      // A guard against runaway splitting, not a measured figure. It was 2x until the close-layer
      // default refined both layers to the gap (DEFAULT_CLOSE_LAYERS, eighth session): the
      // teapot's close shells now grow it to 2.31x and Suzanne to 2.03x.
      expect(growth).toBeLessThan(2.5);
      expect(report.constraintsFailed).toBe(0);
      expect(report.longRemaining).toBe(0);
      const a0 = totalArea(model.mesh.positions, model.mesh.indices);
      expect(Math.abs(totalArea(mesh.positions, mesh.indices) - a0) / a0).toBeLessThan(1e-6);
      if (c.clean) {
        // Nothing long, nothing crossing: without the close-layer split the very same mesh.
        expect(prepareMesh(model.mesh, { mode: 'all', closeLayers: null }).mesh).toBe(model.mesh);
      } else {
        expect(report.trianglesOut).toBeGreaterThan(report.trianglesIn);
      }
    });
  }

  it('teapot and Suzanne: what is split, exactly (deterministic)', async () => {
    const teapot = prepareMesh(generateBuiltin('teapot').mesh, { mode: 'all' }).report;
    // The spout and the handle cut the body wall; nothing is long (a uniform patch grid).
    expect(teapot.longSplit).toBe(0);
    expect(teapot.intersectingPairs).toBeGreaterThan(150);
    const suzanne = prepareMesh((await loadSuzanne()).mesh, { mode: 'all' }).report;
    // The eyes cut the head; the long edges are where the ears and the head meet.
    expect(suzanne.intersectingPairs).toBeGreaterThan(50);
    expect(suzanne.longSplit).toBeGreaterThan(0);
  });
});
