import { mat4, vec3 } from 'gl-matrix';
import { describe, expect, it } from 'vitest';
import { prepareModel, type Model } from '../../src/core/mesh';
import { buildEdges } from '../../src/core/subdivide';
import { BUNNY_TRIANGLES, bunnyModel } from '../../src/core/scenes/bunny';
import {
  BUILTIN_MODELS,
  BuiltinNameError,
  NOMINAL_TRIANGLES,
  builtinInfo,
  builtinNames,
  generateBuiltin,
  parseBuiltinName,
  type Resolution,
} from '../../src/core/scenes/builtins';
import { MODEL_BOUNDING_RADIUS, defaultScene, singleModelScene } from '../../src/core/scenes/default-scene';
import { sphereGeometry } from '../../src/core/scenes/sphere';
import { flatSpongeModel, mengerCells, spongeFaceCount, spongeQuadMesh } from '../../src/core/scenes/sponge';
import { TEAPOT_PATCHES, TEAPOT_PATCH_GROUPS, TEAPOT_VERTICES } from '../../src/core/scenes/teapot-patches';
import { tessellateTeapot, teapotTriangles } from '../../src/core/scenes/teapot';

// Generated once per file: each built-in is a few ms to a few hundred ms.
const cache = new Map<string, Model>();
function model(name: string): Model {
  if (!cache.has(name)) cache.set(name, generateBuiltin(name));
  return cache.get(name)!;
}

function triangles(m: Model): number {
  return m.mesh.indices.length / 3;
}

/** Normalised into [-1,1]^3, centred, largest half-extent 1; unit normals; no degenerate triangles. */
function expectWellFormed(m: Model): void {
  const { positions, normals, indices, bounds } = m.mesh;
  let half = 0;
  for (let a = 0; a < 3; a++) {
    expect(bounds.min[a]).toBeGreaterThanOrEqual(-1 - 1e-6);
    expect(bounds.max[a]).toBeLessThanOrEqual(1 + 1e-6);
    expect(Math.abs(bounds.min[a] + bounds.max[a])).toBeLessThan(1e-5);
    half = Math.max(half, (bounds.max[a] - bounds.min[a]) / 2);
  }
  expect(half).toBeCloseTo(1, 6);
  let badNormals = 0;
  for (let i = 0; i < normals.length; i += 3) {
    const l = Math.hypot(normals[i], normals[i + 1], normals[i + 2]);
    if (!Number.isFinite(l) || Math.abs(l - 1) > 1e-5) badNormals++;
  }
  expect(badNormals).toBe(0);
  const vertexCount = positions.length / 3;
  let degenerate = 0;
  const p = positions;
  for (let t = 0; t < indices.length; t += 3) {
    const a = indices[t] * 3, b = indices[t + 1] * 3, c = indices[t + 2] * 3;
    if (a === b || b === c || a === c || Math.max(a, b, c) >= vertexCount * 3) { degenerate++; continue; }
    const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
    const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
    if (uy * vz - uz * vy === 0 && uz * vx - ux * vz === 0 && ux * vy - uy * vx === 0) degenerate++;
  }
  expect(degenerate).toBe(0);
}

/** Every undirected edge has exactly two triangles, which use it in opposite directions. */
function closedAndOriented(indices: Uint32Array, vertexCount: number): boolean {
  const e = buildEdges(indices, 3, vertexCount);
  // Each use of an edge counts +1 when it runs low -> high and -1 otherwise.
  const direction = new Int32Array(e.count);
  for (let t = 0; t < indices.length; t += 3) {
    for (let i = 0; i < 3; i++) direction[e.faceEdges[t + i]] += indices[t + i] < indices[t + ((i + 1) % 3)] ? 1 : -1;
  }
  for (let i = 0; i < e.count; i++) if (e.faceCount[i] !== 2 || direction[i] !== 0) return false;
  return true;
}

function signedVolume(m: Model): number {
  const p = m.mesh.positions, t = m.mesh.indices;
  let v = 0;
  for (let i = 0; i < t.length; i += 3) {
    const a = t[i] * 3, b = t[i + 1] * 3, c = t[i + 2] * 3;
    v += p[a] * (p[b + 1] * p[c + 2] - p[b + 2] * p[c + 1])
      - p[a + 1] * (p[b] * p[c + 2] - p[b + 2] * p[c])
      + p[a + 2] * (p[b] * p[c + 1] - p[b + 1] * p[c]);
  }
  return v / 6;
}

function eulerCharacteristic(m: Model): number {
  const e = buildEdges(m.mesh.indices, 3, m.mesh.positions.length / 3);
  return m.mesh.positions.length / 3 - e.count + m.mesh.indices.length / 3;
}

/**
 * Closedness of a flat sponge whose rectangles meet at T-junctions: on the lattice of the
 * level-`level` sponge (step 2 / 3^level after normalisation), split every axis-aligned
 * triangle edge into unit lattice steps; a closed, consistently oriented surface uses every
 * directed unit step exactly once and its reverse exactly once. Diagonals (inside a rectangle)
 * are checked whole, the same way.
 */
function latticeClosed(m: Model, level: number): boolean {
  const n = 3 ** level, side = n + 1;
  const p = m.mesh.positions, t = m.mesh.indices;
  const lattice = (v: number, a: number): number => {
    const x = ((p[v * 3 + a] + 1) * n) / 2;
    const r = Math.round(x);
    if (Math.abs(x - r) > 1e-4) throw new Error(`vertex ${v} is off the lattice`);
    return r;
  };
  const id = (c: number[]): number => (c[0] * side + c[1]) * side + c[2];
  const count = new Map<number, number>();
  const add = (from: number, to: number): void => {
    const key = from * side ** 3 + to;
    count.set(key, (count.get(key) ?? 0) + 1);
  };
  for (let i = 0; i < t.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      const a = t[i + k], b = t[i + ((k + 1) % 3)];
      const ca = [0, 1, 2].map((x) => lattice(a, x)), cb = [0, 1, 2].map((x) => lattice(b, x));
      const differing = [0, 1, 2].filter((x) => ca[x] !== cb[x]);
      if (differing.length === 1) {
        const axis = differing[0], step = Math.sign(cb[axis] - ca[axis]);
        const c = ca.slice();
        while (c[axis] !== cb[axis]) {
          const from = id(c);
          c[axis] += step;
          add(from, id(c));
        }
      } else {
        add(id(ca), id(cb));
      }
    }
  }
  for (const [key, k] of count) {
    const from = Math.floor(key / side ** 3), to = key % side ** 3;
    if (k !== 1 || count.get(to * side ** 3 + from) !== 1) return false;
  }
  return true;
}

function surfaceArea(m: Model): number {
  const p = m.mesh.positions, t = m.mesh.indices;
  let area = 0;
  for (let i = 0; i < t.length; i += 3) {
    const a = t[i] * 3, b = t[i + 1] * 3, c = t[i + 2] * 3;
    const u = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
    const v = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
    area += Math.hypot(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]) / 2;
  }
  return area;
}

describe('built-in registry', () => {
  it('lists every built-in, suzanne as loaded elsewhere', () => {
    expect(Object.keys(BUILTIN_MODELS)).toEqual(['sphere', 'sponge', 'sponge-flat', 'teapot', 'bunny', 'suzanne']);
    for (const [key, info] of Object.entries(BUILTIN_MODELS)) expect(info.name).toBe(key);
    expect(builtinInfo('suzanne@1m').loader).toBe('io');
    expect(Object.values(BUILTIN_MODELS).filter((m) => m.loader === 'core').length).toBe(5);
    for (const base of ['sphere', 'sponge', 'teapot', 'bunny']) {
      expect(builtinNames()).toContain(`${base}@100k`);
      expect(builtinNames()).toContain(`${base}@1m`);
    }
  });

  it('parses names with and without a resolution', () => {
    expect(parseBuiltinName('teapot')).toEqual({ base: 'teapot', resolution: 'default' });
    expect(parseBuiltinName('sphere@100k')).toEqual({ base: 'sphere', resolution: '100k' });
    expect(parseBuiltinName('Bunny@1M')).toEqual({ base: 'bunny', resolution: '1m' });
    expect(parseBuiltinName('sponge-flat')).toEqual({ base: 'sponge-flat', resolution: 'default' });
  });

  it('rejects unknown names, listing the valid ones', () => {
    expect(() => parseBuiltinName('spheer')).toThrow(BuiltinNameError);
    expect(() => parseBuiltinName('spheer')).toThrow(/unknown built-in model 'spheer'.*Did you mean 'sphere'\?.*sphere@1m/);
    expect(() => parseBuiltinName('sponge-flat@1m')).toThrow(/'sponge-flat' has no '@1m' variant/);
    expect(() => parseBuiltinName('teapot@10k')).toThrow(/Valid names: sphere, sphere@100k/);
    expect(() => parseBuiltinName('teapot@default')).toThrow(BuiltinNameError);
  });

  it('does not generate suzanne, which src/io loads', () => {
    expect(parseBuiltinName('suzanne@100k')).toEqual({ base: 'suzanne', resolution: '100k' });
    expect(() => generateBuiltin('suzanne')).toThrow(/loaded by src\/io/);
  });

  it('promises variant counts within 0.5x-2x of the nominal size', () => {
    for (const info of Object.values(BUILTIN_MODELS)) {
      for (const r of ['100k', '1m'] as Resolution[]) {
        const v = info.variants[r];
        if (!v || v.triangles === null) continue;
        expect(v.triangles, `${info.name}@${r}`).toBeGreaterThanOrEqual(0.5 * NOMINAL_TRIANGLES[r]);
        expect(v.triangles, `${info.name}@${r}`).toBeLessThanOrEqual(2 * NOMINAL_TRIANGLES[r]);
      }
    }
    expect(builtinInfo('sponge@1m').variants['1m']!.triangles).toBe(1_081_344);
    expect(builtinInfo('teapot').variants['1m']!.triangles).toBe(999_000);
    expect(builtinInfo('bunny').variants['1m']!.triangles).toBe(940_544);
  });

  it('names and sources generated models', () => {
    expect(model('sphere').name).toBe('sphere');
    expect(model('sphere').source).toBe('builtin:sphere');
    expect(model('teapot@100k').name).toBe('teapot@100k');
    expect(model('teapot@100k').source).toBe('builtin:teapot@100k');
    expect(model('bunny').source).toBe('npm:bunny');
  });
});

describe('every core built-in (default and @100k)', () => {
  const names = builtinNames().filter((n) => !n.startsWith('suzanne') && !n.endsWith('@1m') && !n.endsWith('@5m'));
  it.each(names)('%s is well formed and has the promised triangle count', (name) => {
    const m = model(name);
    expectWellFormed(m);
    const { resolution } = parseBuiltinName(name);
    expect(triangles(m)).toBe(builtinInfo(name).variants[resolution]!.triangles);
    if (resolution !== 'default') {
      expect(triangles(m)).toBeGreaterThanOrEqual(0.5 * NOMINAL_TRIANGLES[resolution]);
      expect(triangles(m)).toBeLessThanOrEqual(2 * NOMINAL_TRIANGLES[resolution]);
    }
  });

  it('default resolutions are about 10k triangles where the generator decides', () => {
    expect(triangles(model('sphere'))).toBe(9_800);
    expect(triangles(model('teapot'))).toBe(10_712);
    expect(triangles(model('sponge'))).toBe(33_792);
    expect(triangles(model('bunny'))).toBe(BUNNY_TRIANGLES);
  });
});

describe('sphere', () => {
  it('has every vertex on the unit sphere, normals radial, and is closed and outward', () => {
    const m = model('sphere');
    const { positions, normals } = m.mesh;
    let worst = 0, worstNormal = 0;
    for (let i = 0; i < positions.length; i += 3) {
      worst = Math.max(worst, Math.abs(Math.hypot(positions[i], positions[i + 1], positions[i + 2]) - 1));
      worstNormal = Math.max(worstNormal, Math.hypot(normals[i] - positions[i], normals[i + 1] - positions[i + 1], normals[i + 2] - positions[i + 2]));
    }
    expect(worst).toBeLessThan(1e-6);
    expect(worstNormal).toBeLessThan(1e-6);
    expect(closedAndOriented(m.mesh.indices, positions.length / 3)).toBe(true);
    expect(eulerCharacteristic(m)).toBe(2);
    // A fine inscribed polyhedron: just under 4/3 pi.
    expect(signedVolume(m)).toBeLessThan((4 / 3) * Math.PI);
    expect(signedVolume(m)).toBeGreaterThan(0.995 * (4 / 3) * Math.PI);
  });

  it('sphere@1m has ~1M triangles, all on the sphere', () => {
    const m = model('sphere@1m');
    expect(triangles(m)).toBe(998_000);
    expectWellFormed(m);
    const p = m.mesh.positions;
    let worst = 0;
    for (let i = 0; i < p.length; i += 3) worst = Math.max(worst, Math.abs(Math.hypot(p[i], p[i + 1], p[i + 2]) - 1));
    expect(worst).toBeLessThan(1e-6);
    expect(closedAndOriented(m.mesh.indices, p.length / 3)).toBe(true);
  });

  it('rejects impossible parameters', () => {
    expect(() => sphereGeometry(2, 10)).toThrow(/segments/);
    expect(() => sphereGeometry(10, 1)).toThrow(/rings/);
  });
});

describe('sponge', () => {
  it('solid has 20^level cells and 2 * 20^L + 4 * 8^L exterior faces', () => {
    expect(mengerCells(1).reduce((a, b) => a + b, 0)).toBe(20);
    expect(mengerCells(2).reduce((a, b) => a + b, 0)).toBe(400);
    expect(spongeFaceCount(2)).toBe(1056);
    expect(spongeQuadMesh(2).quads.length / 4).toBe(1056);
    expect(spongeQuadMesh(1).quads.length / 4).toBe(72);
  });

  it('smoothed surface is closed, outward, of genus 81 (level 2), with rounded corners', () => {
    const m = model('sponge');
    expect(closedAndOriented(m.mesh.indices, m.mesh.positions.length / 3)).toBe(true);
    // Subdivision keeps topology: V - E + F of the level-2 sponge surface is 2 - 2 * 81.
    expect(eulerCharacteristic(m)).toBe(-160);
    expect(signedVolume(m)).toBeGreaterThan(0);
    // The solid's corners are rounded off: no vertex near (+-1, +-1, +-1).
    const p = m.mesh.positions;
    let cornerMost = 0;
    for (let i = 0; i < p.length; i += 3) cornerMost = Math.max(cornerMost, Math.min(Math.abs(p[i]), Math.abs(p[i + 1]), Math.abs(p[i + 2])));
    expect(cornerMost).toBeLessThan(0.95);
  });

  it('@100k smoothed surface is closed too', () => {
    const m = model('sponge@100k');
    expect(closedAndOriented(m.mesh.indices, m.mesh.positions.length / 3)).toBe(true);
    expect(eulerCharacteristic(m)).toBe(-160);
  });

  it('sponge-flat is closed up to T-junctions, outward, flat-shaded, and far coarser than unit faces', () => {
    const merged = model('sponge-flat');
    const unit = flatSpongeModel(2, false, 'unit');
    expect(triangles(unit)).toBe(2 * 1056);
    expect(triangles(merged)).toBe(1176);
    expect(triangles(merged)).toBeLessThan(0.6 * triangles(unit));
    expect(latticeClosed(unit, 2)).toBe(true);
    expect(latticeClosed(merged, 2)).toBe(true);
    // Same surface: area 1056 unit faces of (2/9)^2, and the same enclosed volume.
    expect(surfaceArea(merged)).toBeCloseTo(1056 * (2 / 9) ** 2, 4);
    expect(surfaceArea(unit)).toBeCloseTo(1056 * (2 / 9) ** 2, 4);
    expect(signedVolume(merged)).toBeCloseTo(400 * (2 / 9) ** 3, 4);
    // Flat shading: every normal is an axis direction.
    const nrm = merged.mesh.normals;
    for (let i = 0; i < nrm.length; i += 3) {
      expect(Math.abs(nrm[i]) + Math.abs(nrm[i + 1]) + Math.abs(nrm[i + 2])).toBeCloseTo(1, 6);
    }
    // The merge makes long triangles: some span the whole sponge (length 2 after normalisation).
    const p = merged.mesh.positions, t = merged.mesh.indices;
    let longest = 0;
    for (let i = 0; i < t.length; i++) {
      const a = t[i] * 3, b = t[i - (i % 3) + ((i + 1) % 3)] * 3;
      longest = Math.max(longest, Math.hypot(p[a] - p[b], p[a + 1] - p[b + 1], p[a + 2] - p[b + 2]));
    }
    expect(longest).toBeGreaterThanOrEqual(2);
  });

  it('the lattice check catches an open surface', () => {
    const m = model('sponge-flat');
    const holed = { ...m, mesh: { ...m.mesh, indices: m.mesh.indices.slice(3) } };
    expect(latticeClosed(holed, 2)).toBe(false);
  });
});

/** Segment p-q against triangle a-b-c (Moller-Trumbore), strictly inside both. */
function segmentHitsTriangle(p: number[], q: number[], a: number[], b: number[], c: number[]): boolean {
  const d = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
  const e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]], e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
  const h = [d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2], d[0] * e2[1] - d[1] * e2[0]];
  const det = e1[0] * h[0] + e1[1] * h[1] + e1[2] * h[2];
  if (Math.abs(det) < 1e-12) return false;
  const s = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
  const u = (s[0] * h[0] + s[1] * h[1] + s[2] * h[2]) / det;
  if (u <= 0 || u >= 1) return false;
  const qv = [s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2], s[0] * e1[1] - s[1] * e1[0]];
  const v = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) / det;
  if (v <= 0 || u + v >= 1) return false;
  const t = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) / det;
  return t > 0 && t < 1;
}

describe('teapot', () => {
  const n = 6;
  const tess = tessellateTeapot(n);
  const inGroup = (tri: number, g: keyof typeof TEAPOT_PATCH_GROUPS): boolean =>
    tess.patchOfTriangle[tri] >= TEAPOT_PATCH_GROUPS[g][0] && tess.patchOfTriangle[tri] < TEAPOT_PATCH_GROUPS[g][1];
  const corners = Array.from(tess.indices, (v) => [tess.positions[v * 3], tess.positions[v * 3 + 1], tess.positions[v * 3 + 2]]);
  const corner = (tri: number, k: number): number[] => corners[tri * 3 + k];
  /** Does some edge of a `from` triangle pierce some `into` triangle? */
  const pierces = (from: keyof typeof TEAPOT_PATCH_GROUPS, into: keyof typeof TEAPOT_PATCH_GROUPS): number => {
    const triCount = tess.indices.length / 3;
    let hits = 0;
    for (let s = 0; s < triCount; s++) {
      if (!inGroup(s, from)) continue;
      for (let k = 0; k < 3; k++) {
        const p = corner(s, k), q = corner(s, (k + 1) % 3);
        for (let b = 0; b < triCount; b++) {
          if (inGroup(b, into) && segmentHitsTriangle(p, q, corner(b, 0), corner(b, 1), corner(b, 2))) hits++;
        }
      }
    }
    return hits;
  };

  it('has the 32 Newell patches over 306 control points', () => {
    expect(TEAPOT_PATCHES.length).toBe(32 * 16);
    expect(TEAPOT_VERTICES.length).toBe(306 * 3);
    expect(Math.max(...TEAPOT_PATCHES)).toBe(305);
    const groups = Object.values(TEAPOT_PATCH_GROUPS).map(([a, b]) => b - a);
    expect(groups).toEqual([4, 8, 4, 4, 8, 4]);
    expect(new Set(tess.patchOfTriangle).size).toBe(32);
  });

  it('tessellates 2 n^2 triangles per patch and drops the 8 n pole triangles', () => {
    expect(tess.indices.length / 3).toBe(32 * 2 * n * n);
    const m = model('teapot');
    expect(triangles(m)).toBe(teapotTriangles(13));
    expect(m.report.droppedDegenerate).toBe(8 * 13);
  });

  it('welds the patch seams: only the 16 n edges of the open rims are boundaries', () => {
    // Leave out the pole triangles (a repeated corner), as prepareModel does.
    const t = tess.indices;
    const kept: number[] = [];
    for (let i = 0; i < t.length; i += 3) {
      if (t[i] !== t[i + 1] && t[i + 1] !== t[i + 2] && t[i] !== t[i + 2]) kept.push(t[i], t[i + 1], t[i + 2]);
    }
    expect(kept.length / 3).toBe(teapotTriangles(n));
    const e = buildEdges(Uint32Array.from(kept), 3, tess.positions.length / 3);
    const direction = new Int32Array(e.count);
    for (let i = 0; i < kept.length; i++) {
      const next = kept[i - (i % 3) + ((i + 1) % 3)];
      direction[e.faceEdges[i]] += kept[i] < next ? 1 : -1;
    }
    let boundary = 0, over = 0, flipped = 0;
    for (let i = 0; i < e.count; i++) {
      if (e.faceCount[i] === 1) boundary++;
      if (e.faceCount[i] > 2) over++;
      if (e.faceCount[i] === 2 && direction[i] !== 0) flipped++;
    }
    expect(flipped).toBe(0); // neighbouring patches wind the same way across every seam
    // Open rims: rim inner edge and lid outer edge (4 patches each), spout base and tip, and
    // both handle ends (2 patches each). Unwelded seams would add 2 boundary edges per seam edge.
    expect(boundary).toBe(16 * n);
    expect(over).toBe(0);
  });

  it('keeps the intersections: the spout and the handle pierce the body', () => {
    expect(pierces('spout', 'body')).toBeGreaterThan(0);
    expect(pierces('handle', 'body')).toBeGreaterThan(0);
    // Control: the lid sits inside the rim with a gap and touches nothing.
    expect(pierces('lid', 'body')).toBe(0);
    expect(pierces('lid', 'rim')).toBe(0);
  });

  it('faces outward: body normals point away from the vertical axis, the spout to +X', () => {
    const m = prepareModel('teapot6', 'test', { positions: tess.positions, indices: tess.indices });
    // prepareModel keeps the vertex numbering, so tess vertex i is model vertex i; normals do
    // not change under its uniform scale and shift, so compare them with data-space positions.
    const p = tess.positions, nrm = m.mesh.normals;
    const body = new Set<number>();
    for (let tri = 0; tri < tess.indices.length / 3; tri++) {
      if (inGroup(tri, 'body')) for (let k = 0; k < 3; k++) body.add(tess.indices[tri * 3 + k]);
    }
    // Two rings of 4 patches, (n + 1) rows of 4 n welded columns each, sharing one row.
    expect(body.size).toBe(4 * n * (2 * n + 1));
    let outward = 0;
    for (const v of body) if (nrm[v * 3] * p[v * 3] + nrm[v * 3 + 2] * p[v * 3 + 2] > 0) outward++;
    expect(outward).toBe(body.size);
    // Every patch faces out. Patches run v around their body of revolution or tube, so at the
    // middle row u = 1/2 the chord midpoint of S(u, 0) and S(u, 1) lies inside, and the normal
    // at S(u, 1/2) points away from it; the nearly flat bottom patches face down instead.
    const half = n / 2;
    for (let patch = 0; patch < 32; patch++) {
      const grid = (i: number, j: number): number => {
        const tri = patch * 2 * n * n + 2 * (i * n + Math.min(j, n - 1));
        return tess.indices[tri * 3 + (j === n ? 1 : 0)];
      };
      const mid = grid(half, half), a = grid(half, 0), b = grid(half, n);
      const dir = [0, 1, 2].map((k) => p[mid * 3 + k] - (p[a * 3 + k] + p[b * 3 + k]) / 2);
      if (patch >= TEAPOT_PATCH_GROUPS.bottom[0]) dir.splice(0, 3, 0, -1, 0);
      const dot = dir[0] * nrm[mid * 3] + dir[1] * nrm[mid * 3 + 1] + dir[2] * nrm[mid * 3 + 2];
      expect(dot, `patch ${patch}`).toBeGreaterThan(0);
    }
    // Y up, spout at +X: the highest-x point is the spout tip, high above the base.
    let maxX = -Infinity, yAtMaxX = 0;
    for (let i = 0; i < p.length; i += 3) if (p[i] > maxX) { maxX = p[i]; yAtMaxX = p[i + 1]; }
    expect(maxX).toBeGreaterThan(3.2);
    expect(yAtMaxX).toBeGreaterThan(2.3);
    expect(m.mesh.bounds.max[0]).toBeCloseTo(1, 6);
  });
});

describe('bunny', () => {
  it('is the closed, outward 3,674-triangle package mesh', () => {
    const m = model('bunny');
    expect(triangles(m)).toBe(3674);
    expect(m.report.droppedDegenerate).toBe(0);
    expect(closedAndOriented(m.mesh.indices, m.mesh.positions.length / 3)).toBe(true);
    expect(signedVolume(m)).toBeGreaterThan(0);
  });

  it('@100k is two Loop levels, still closed and of the same genus', () => {
    const base = model('bunny'), m = model('bunny@100k');
    expect(triangles(m)).toBe(3674 * 16);
    expect(closedAndOriented(m.mesh.indices, m.mesh.positions.length / 3)).toBe(true);
    expect(eulerCharacteristic(m)).toBe(eulerCharacteristic(base));
    // Smoothing changes the shape only a little: the volume stays within a few percent.
    expect(signedVolume(m) / signedVolume(base)).toBeGreaterThan(0.9);
    expect(signedVolume(m) / signedVolume(base)).toBeLessThan(1.05);
  });

  it('levels are explicit', () => {
    expect(triangles(bunnyModel(1))).toBe(3674 * 4);
  });
});

describe('default scene', () => {
  const scene = defaultScene({
    sphere: model('sphere'),
    sponge: model('sponge'),
    teapot: model('teapot'),
    suzanne: model('bunny'), // stand-in: suzanne is loaded by src/io
  });

  it('places the four models with fixed rotations', () => {
    expect(scene.objects.map((o) => o.name)).toEqual(['sphere', 'sponge', 'teapot', 'suzanne']);
    for (const o of scene.objects) {
      const m = o.modelMatrix;
      // The 3x3 part is a rotation (orthonormal, det 1), and not the identity.
      const r = mat4.clone(m);
      r[12] = r[13] = r[14] = 0;
      const rt = mat4.transpose(mat4.create(), r);
      const prod = mat4.multiply(mat4.create(), r, rt);
      for (let i = 0; i < 16; i++) expect(prod[i]).toBeCloseTo(mat4.create()[i], 6);
      expect(mat4.determinant(r)).toBeCloseTo(1, 6);
      expect(mat4.equals(r, mat4.create())).toBe(false);
    }
  });

  it('keeps every pair of bounding spheres disjoint', () => {
    const c = scene.objects.map((o) => [o.modelMatrix[12], o.modelMatrix[13], o.modelMatrix[14]]);
    for (let i = 0; i < c.length; i++) {
      for (let j = i + 1; j < c.length; j++) {
        expect(Math.hypot(c[i][0] - c[j][0], c[i][1] - c[j][1], c[i][2] - c[j][2])).toBeGreaterThan(2 * MODEL_BOUNDING_RADIUS);
      }
    }
  });

  it('holds every vertex of every object within radius, and each object within its sphere', () => {
    const v = vec3.create();
    for (const o of scene.objects) {
      const p = o.model.mesh.positions;
      const centre = vec3.fromValues(o.modelMatrix[12], o.modelMatrix[13], o.modelMatrix[14]);
      let far = 0, farFromCentre = 0;
      for (let i = 0; i < p.length; i += 3) {
        vec3.transformMat4(v, vec3.fromValues(p[i], p[i + 1], p[i + 2]), o.modelMatrix);
        far = Math.max(far, vec3.length(v));
        farFromCentre = Math.max(farFromCentre, vec3.distance(v, centre));
      }
      expect(far).toBeLessThanOrEqual(scene.radius);
      expect(farFromCentre).toBeLessThanOrEqual(MODEL_BOUNDING_RADIUS + 1e-6);
    }
    // The radius is the layout bound, not a loose guess.
    expect(scene.radius).toBeCloseTo(2.2 * Math.SQRT2 + Math.sqrt(3), 6);
  });

  it('singleModelScene puts one model at the origin', () => {
    const s = singleModelScene(model('teapot'));
    expect(s.objects.length).toBe(1);
    expect(mat4.equals(s.objects[0].modelMatrix, mat4.create())).toBe(true);
    expect(s.radius).toBeCloseTo(Math.sqrt(3), 12);
    expect(s.name).toBe('teapot');
  });
});
