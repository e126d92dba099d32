// Watertightness through every stage of the preprocessing: a closed mesh (every geometric
// edge used exactly twice, by position) stays closed after the long-edge split, the
// intersection cut and the close-layer split. Where a mesh crosses itself, the crossing
// curve is shared by the pieces of both surfaces (4 uses), and each surface on its own stays
// closed: a cut point on an edge is a vertex of the triangles on both sides of that edge.
import { existsSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import type { Mesh, Model } from '../../src/core/mesh';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { CLOSED_STRESS_KINDS, stressModel } from '../../src/core/scenes/stress';
import { prepareMesh, type PreparedMesh, type SplitMode } from '../../src/core/split/index';
import { splitCloseLayers } from '../../src/core/split/close-layers';
import { weldByPosition } from '../../src/core/split/bvh';
import { loadModelFile } from '../../src/io/load';
import { components, describeHistogram, edgeUseHistogram } from '../support/edge-use';

// ../shared/models beside the checkout; OCTOSORT_SHARED_MODELS overrides it (a worktree elsewhere).
const SHARED = process.env.OCTOSORT_SHARED_MODELS
  ? new URL(`file://${process.env.OCTOSORT_SHARED_MODELS.replace(/\/?$/, '/')}`)
  : new URL('../../../shared/models/', import.meta.url);
const haveShared = existsSync(new URL('cow.obj', SHARED));
if (!haveShared) console.warn('[split-watertight] ../shared/models is absent: cow, spot, fandisk, rocker-arm are skipped');

const STAGES: SplitMode[] = ['long', 'intersections', 'all'];

function onlyTwice(h: Map<number, number>): boolean {
  return h.size === 1 && h.has(2);
}

function allEven(h: Map<number, number>): boolean {
  return [...h.keys()].every((n) => n % 2 === 0);
}

/**
 * The input is closed; the output must be: every edge used an even number of times, and,
 * when `partsSimple` (no part crosses itself), each input part's own pieces use every edge
 * exactly twice.
 */
function expectClosed(name: string, input: Mesh, out: PreparedMesh, partsSimple: boolean): void {
  const whole = edgeUseHistogram(out.mesh);
  expect(allEven(whole), `${name}: edge uses ${describeHistogram(whole)}`).toBe(true);
  if (!partsSimple) return;
  const part = components(input);
  for (const c of new Set(part)) {
    const h = edgeUseHistogram(out.mesh, (t) => part[out.source[t]] === c);
    expect(onlyTwice(h), `${name}, part ${c}: edge uses ${describeHistogram(h)}`).toBe(true);
  }
}

/** Triangles with two corners at one position, and triangles with the same three positions as an earlier one. */
function flawedPieces(m: Mesh): { degenerate: number; duplicates: number } {
  const canon = weldByPosition(m.positions);
  const seen = new Set<string>();
  let degenerate = 0, duplicates = 0;
  for (let t = 0; t < m.indices.length / 3; t++) {
    const v = [canon[m.indices[t * 3]], canon[m.indices[t * 3 + 1]], canon[m.indices[t * 3 + 2]]];
    if (v[0] === v[1] || v[1] === v[2] || v[2] === v[0]) degenerate++;
    const key = v.sort((a, b) => a - b).join(',');
    if (seen.has(key)) duplicates++;
    seen.add(key);
  }
  return { degenerate, duplicates };
}

interface Case { name: string; load: () => Promise<Model>; partsSimple: boolean; needsShared?: boolean }

const shared = (file: string) => async (): Promise<Model> => loadModelFile(file, readFileSync(new URL(file, SHARED)));

const CASES: Case[] = [
  { name: 'sphere', load: async () => generateBuiltin('sphere'), partsSimple: true },
  { name: 'sponge', load: async () => generateBuiltin('sponge'), partsSimple: true },
  { name: 'bunny', load: async () => generateBuiltin('bunny'), partsSimple: true },
  // The cow crosses itself (4-use edges after the cut), the others are simple.
  { name: 'cow', load: shared('cow.obj'), partsSimple: false, needsShared: true },
  { name: 'spot', load: shared('spot.obj'), partsSimple: true, needsShared: true },
  { name: 'fandisk', load: shared('fandisk.obj'), partsSimple: true, needsShared: true },
  { name: 'rocker-arm', load: shared('rocker-arm.obj'), partsSimple: true, needsShared: true },
  ...CLOSED_STRESS_KINDS.flatMap((kind) => [1, 2].map((seed) => ({
    name: `stress:${kind}#${seed}`, load: async () => stressModel(kind, seed), partsSimple: true,
  }))),
];

describe('the split keeps closed meshes closed (edge use by position)', () => {
  for (const c of CASES) {
    it.skipIf(c.needsShared && !haveShared)(`${c.name}: through long, intersections and all`, async () => {
      const m = (await c.load()).mesh;
      expect(onlyTwice(edgeUseHistogram(m)), `${c.name} is not closed to begin with`).toBe(true);
      for (const mode of STAGES) expectClosed(`${c.name} ${mode}`, m, prepareMesh(m, { mode }), c.partsSimple);
    });
  }

  it('two interpenetrating boxes: the cut really happens, and each box stays closed', () => {
    for (const seed of [1, 2, 3]) {
      const m = stressModel('boxes', seed).mesh;
      const out = prepareMesh(m, { mode: 'intersections' });
      expect(out.report.intersectingPairs).toBeGreaterThan(4);
      const whole = edgeUseHistogram(out.mesh);
      // The crossing curve: edges used by both boxes' pieces.
      expect(whole.get(4) ?? 0).toBeGreaterThan(4);
      expectClosed(`boxes#${seed}`, m, out, true);
    }
  });

  // The cut leaves slivers with two corners 1 ulp apart; when both of a sliver's long edges
  // are marked (toGap and partners split both layers), their midpoints round to one float32
  // point. The collapsed pieces used to be emitted: degenerate triangles, extra edge uses
  // ("part 0: edge uses 2:796, 4:16, 6:3") and, bisected again, duplicates drawn twice.
  it('the cut boxes refined with toGap and with partners: no degenerate or duplicate piece, each box closed', () => {
    const configs = [
      ...[1, 2, 3].map((rounds) => ({ rounds, toGap: true })),
      ...[1, 2].map((rounds) => ({ rounds, partners: true })),
    ];
    for (const seed of [1, 2]) {
      const m = stressModel('boxes', seed).mesh;
      for (const cfg of configs) {
        const name = `boxes#${seed} ${JSON.stringify(cfg)}`;
        const out = prepareMesh(m, { mode: 'all', closeLayers: { factor: 4, minEdgeOfMedian: 1, minFacing: 0.5, ...cfg } });
        expect(out.report.closeSplit, `${name}: the close-layer split ran`).toBeGreaterThan(0);
        expect(flawedPieces(out.mesh), name).toEqual({ degenerate: 0, duplicates: 0 });
        expectClosed(name, m, out, true);
      }
    }
  });

  it('the close-layer split alone, forced to split much (thin shell, two rounds)', () => {
    const m = stressModel('thin-shell', 1).mesh;
    const r = splitCloseLayers(m.positions, m.normals, m.indices, { factor: 1, minEdge: 0, maxRounds: 2, minFacing: 0.5 });
    expect(r.split).toBeGreaterThan(1000);
    const h = edgeUseHistogram({ ...m, positions: r.positions, normals: r.normals, indices: r.indices });
    expect(onlyTwice(h), describeHistogram(h)).toBe(true);
  });
});
