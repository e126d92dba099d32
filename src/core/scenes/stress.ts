// Stress meshes for the preprocessing: shapes nobody tuned the split on, made to provoke each
// failure mode of fixed orders and of re-tessellation. Pure and seeded: the same (kind, seed)
// always gives the same bits, so quality numbers and growth counts are reproducible.
//
// Each kind records whether it is closed (every edge used by exactly two triangles, by
// position): watertightness tests run the closed ones through every stage of the split.
//
//   thin-shell       a noisy sphere and an inner offset copy (reversed) at 1% of the radius:
//                    two close layers everywhere, closed
//   folded-sheet     an open sheet rolled up three turns: layers at gaps 0.25 .. 0.005
//   crossing-planes  three planar grids crossing each other (and a fourth tilted one): cuts
//   stacked-layers   wavy grids at gaps 0.4 .. 0.002, shifted and rotated (the closest cross)
//   non-manifold     three fins on one edge, a box without a lid, a duplicated face
//   cad-strips       a coarse cylinder (long side strips, fan caps) and a thin slab over it
//   scanned-noise    an icosphere with seeded radial noise: bumpy, closed, not self-crossing
//   boxes            two interpenetrating closed boxes merged into one mesh: closed, crossing
//   blobs            four interpenetrating noisy spheres: closed, many crossing curves
//
// Sizes are 1k-20k triangles: small enough for the CPU reference in tests.

import { prepareModel, type Model } from '../mesh';

export const STRESS_KINDS = [
  'thin-shell', 'folded-sheet', 'crossing-planes', 'stacked-layers', 'non-manifold',
  'cad-strips', 'scanned-noise', 'boxes', 'blobs',
] as const;
export type StressKind = (typeof STRESS_KINDS)[number];

/** Kinds whose mesh is closed (each edge used exactly twice, by position), self-crossing or not. */
export const CLOSED_STRESS_KINDS: readonly StressKind[] = ['thin-shell', 'cad-strips', 'scanned-noise', 'boxes', 'blobs'];

/** Seeded uniform [0, 1) (mulberry32): small, fast, and the same on every engine. */
export function seededRandom(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** Growable positions + indices; parts are appended with their own vertex numbering. */
class Builder {
  readonly positions: number[] = [];
  readonly indices: number[] = [];

  vertex(x: number, y: number, z: number): number {
    this.positions.push(x, y, z);
    return this.positions.length / 3 - 1;
  }

  triangle(a: number, b: number, c: number): void {
    this.indices.push(a, b, c);
  }

  /** A (nu x nv)-cell grid over f(u, v), u, v in [0, 1]; two triangles per cell. */
  grid(nu: number, nv: number, f: (u: number, v: number) => [number, number, number], flip = false): void {
    const base = this.positions.length / 3;
    for (let j = 0; j <= nv; j++) for (let i = 0; i <= nu; i++) this.vertex(...f(i / nu, j / nv));
    const at = (i: number, j: number): number => base + j * (nu + 1) + i;
    for (let j = 0; j < nv; j++) {
      for (let i = 0; i < nu; i++) {
        const a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
        if (flip) { this.triangle(a, c, b); this.triangle(a, d, c); } else { this.triangle(a, b, c); this.triangle(a, c, d); }
      }
    }
  }

  /**
   * A closed sphere-like surface: an icosahedron subdivided `level` times, each vertex at
   * radius r(direction). Shared vertices, so closed by construction. `inward` reverses winding.
   */
  sphere(level: number, r: (x: number, y: number, z: number) => number, centre: [number, number, number], inward = false): void {
    const { pos, idx } = icosphere(level);
    const base = this.positions.length / 3;
    for (let v = 0; v < pos.length; v += 3) {
      const x = pos[v], y = pos[v + 1], z = pos[v + 2], s = r(x, y, z);
      this.vertex(centre[0] + x * s, centre[1] + y * s, centre[2] + z * s);
    }
    for (let t = 0; t < idx.length; t += 3) {
      if (inward) this.triangle(base + idx[t], base + idx[t + 2], base + idx[t + 1]);
      else this.triangle(base + idx[t], base + idx[t + 1], base + idx[t + 2]);
    }
  }

  /** A closed box (8 shared corners, 12 triangles) transformed by `f`. */
  box(f: (x: number, y: number, z: number) => [number, number, number]): void {
    const base = this.positions.length / 3;
    for (let k = 0; k < 8; k++) this.vertex(...f(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1));
    // Faces as corner quads, counter-clockwise from outside.
    const faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    for (const [a, b, c, d] of faces) { this.triangle(base + a, base + b, base + c); this.triangle(base + a, base + c, base + d); }
  }
}

/** Unit icosphere: 20 * 4^level triangles, vertices on the unit sphere, shared. */
function icosphere(level: number): { pos: number[]; idx: number[] } {
  const g = (1 + Math.sqrt(5)) / 2;
  const pos: number[] = [];
  for (const [x, y, z] of [[-1, g, 0], [1, g, 0], [-1, -g, 0], [1, -g, 0], [0, -1, g], [0, 1, g], [0, -1, -g], [0, 1, -g], [g, 0, -1], [g, 0, 1], [-g, 0, -1], [-g, 0, 1]]) {
    const l = Math.hypot(x, y, z);
    pos.push(x / l, y / l, z / l);
  }
  let idx = [0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
    3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1];
  for (let l = 0; l < level; l++) {
    const mids = new Map<number, number>();
    const mid = (a: number, b: number): number => {
      const key = Math.min(a, b) * 1048576 + Math.max(a, b);
      let v = mids.get(key);
      if (v === undefined) {
        const x = pos[a * 3] + pos[b * 3], y = pos[a * 3 + 1] + pos[b * 3 + 1], z = pos[a * 3 + 2] + pos[b * 3 + 2];
        const s = 1 / Math.hypot(x, y, z);
        v = pos.length / 3;
        pos.push(x * s, y * s, z * s);
        mids.set(key, v);
      }
      return v;
    };
    const next: number[] = [];
    for (let t = 0; t < idx.length; t += 3) {
      const a = idx[t], b = idx[t + 1], c = idx[t + 2];
      const ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.push(a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca);
    }
    idx = next;
  }
  return { pos, idx };
}

/** Smooth seeded noise on the sphere: a sum of random low-frequency waves (no lattice). */
function sphereNoise(rand: () => number, waves: number, maxFrequency: number): (x: number, y: number, z: number) => number {
  const w: number[] = [];
  for (let i = 0; i < waves; i++) {
    const dx = rand() * 2 - 1, dy = rand() * 2 - 1, dz = rand() * 2 - 1, l = Math.hypot(dx, dy, dz) || 1;
    w.push(dx / l, dy / l, dz / l, 1 + rand() * (maxFrequency - 1), rand() * 2 * Math.PI);
  }
  return (x, y, z) => {
    let s = 0;
    for (let i = 0; i < w.length; i += 5) s += Math.sin(w[i + 3] * (w[i] * x + w[i + 1] * y + w[i + 2] * z) + w[i + 4]);
    return s / Math.sqrt(waves);
  };
}

function rotation(rand: () => number): (x: number, y: number, z: number) => [number, number, number] {
  // Random axis and angle (Rodrigues): generic orientations, no face aligned with an axis.
  const ax = rand() * 2 - 1, ay = rand() * 2 - 1, az = rand() * 2 - 1, l = Math.hypot(ax, ay, az) || 1;
  const kx = ax / l, ky = ay / l, kz = az / l, th = rand() * Math.PI, c = Math.cos(th), s = Math.sin(th);
  return (x, y, z) => {
    const d = kx * x + ky * y + kz * z;
    return [
      x * c + (ky * z - kz * y) * s + kx * d * (1 - c),
      y * c + (kz * x - kx * z) * s + ky * d * (1 - c),
      z * c + (kx * y - ky * x) * s + kz * d * (1 - c),
    ];
  };
}

function build(kind: StressKind, rand: () => number): Builder {
  const b = new Builder();
  switch (kind) {
    case 'thin-shell': {
      const noise = sphereNoise(rand, 6, 4);
      b.sphere(4, (x, y, z) => 1 + 0.08 * noise(x, y, z), [0, 0, 0]);
      b.sphere(4, (x, y, z) => 0.99 + 0.08 * noise(x, y, z), [0, 0, 0], true);
      break;
    }
    case 'folded-sheet': {
      // A sheet rolled up three turns: neighbouring turns are layers whose gap shrinks from
      // 0.25 to 0.005 along y, so every size/gap ratio occurs somewhere.
      const turns = 3;
      b.grid(60 * turns, 16, (u, v) => {
        const th = u * turns * 2 * Math.PI, gap = 0.25 * (1 - v) + 0.005 * v;
        const r = 0.15 + (gap * th) / (2 * Math.PI);
        return [r * Math.cos(th), v * 2 - 1, r * Math.sin(th)];
      });
      break;
    }
    case 'crossing-planes': {
      const R = rotation(rand);
      b.grid(24, 24, (u, v) => R(u * 2 - 1, v * 2 - 1, 0.05));
      b.grid(24, 24, (u, v) => R(u * 2 - 1, 0.03, v * 2 - 1));
      b.grid(24, 24, (u, v) => R(0.02, u * 2 - 1, v * 2 - 1));
      b.grid(20, 20, (u, v) => R(u * 2 - 1, v * 2 - 1, (u * 2 - 1) * 0.7 + (v - 0.5) * 0.3));
      break;
    }
    case 'stacked-layers': {
      const gaps = [0.4, 0.1, 0.03, 0.01, 0.002];
      let z = -0.5;
      const layer = (zz: number, twist: number, shift: number, n: number): void => b.grid(n, n, (u, v) => {
        const x = u * 2 - 1, y = v * 2 - 1, c = Math.cos(twist), s = Math.sin(twist);
        return [x * c - y * s + shift, x * s + y * c, zz + 0.02 * Math.sin(3 * x + 2 * y)];
      });
      layer(z, 0, 0, 16);
      for (let i = 0; i < gaps.length; i++) {
        z += gaps[i];
        layer(z, rand() * 0.5, (rand() - 0.5) * 0.2, 8 + Math.floor(rand() * 20));
      }
      break;
    }
    case 'non-manifold': {
      // Three fins on one edge (the z axis), at 0, 100 and 230 degrees.
      for (const deg of [0, 100, 230]) {
        const a = (deg * Math.PI) / 180;
        b.grid(10, 20, (u, v) => [Math.cos(a) * u, Math.sin(a) * u, v * 2 - 1]);
      }
      // A lidless box beside them (open), of quads with shared vertices per side.
      const s = 0.4, o = [-0.6, -0.6, 0];
      b.grid(8, 8, (u, v) => [o[0] + (u - 0.5) * s, o[1] + (v - 0.5) * s, o[2] - s / 2], true);
      b.grid(8, 8, (u, v) => [o[0] + (u - 0.5) * s, o[1] - s / 2, o[2] + (v - 0.5) * s]);
      b.grid(8, 8, (u, v) => [o[0] + (u - 0.5) * s, o[1] + s / 2, o[2] + (v - 0.5) * s], true);
      b.grid(8, 8, (u, v) => [o[0] - s / 2, o[1] + (u - 0.5) * s, o[2] + (v - 0.5) * s], true);
      b.grid(8, 8, (u, v) => [o[0] + s / 2, o[1] + (u - 0.5) * s, o[2] + (v - 0.5) * s]);
      // A duplicated face (two coincident grids, one reversed): z-fighting layers.
      b.grid(6, 6, (u, v) => [0.3 + u * 0.5, -0.9 + v * 0.5, 0.5]);
      b.grid(6, 6, (u, v) => [0.3 + u * 0.5, -0.9 + v * 0.5, 0.5], true);
      break;
    }
    case 'cad-strips': {
      // A closed 24-sided cylinder: each side is one long strip of 2 triangles, caps are fans.
      const n = 24, h = 1.6, r = 0.5;
      const top = b.vertex(0, 0, h / 2), bottom = b.vertex(0, 0, -h / 2);
      const ring = (z: number): number[] => {
        const ids: number[] = [];
        for (let i = 0; i < n; i++) ids.push(b.vertex(r * Math.cos((2 * Math.PI * i) / n), r * Math.sin((2 * Math.PI * i) / n), z));
        return ids;
      };
      const up = ring(h / 2), down = ring(-h / 2);
      for (let i = 0; i < n; i++) {
        const j = (i + 1) % n;
        b.triangle(down[i], down[j], up[j]); b.triangle(down[i], up[j], up[i]);
        b.triangle(top, up[i], up[j]); b.triangle(bottom, down[j], down[i]);
      }
      // A thin closed slab (a box of 12 triangles: long faces) 0.01 above the cylinder's side.
      const R = (x: number, y: number, z: number): [number, number, number] => [x * 0.9, y * 0.05 + 0.56, z * 0.7];
      b.box(R);
      break;
    }
    case 'scanned-noise': {
      const noise = sphereNoise(rand, 12, 9);
      const p = [0, 0, 0] as [number, number, number];
      b.sphere(5, (x, y, z) => 1 + 0.05 * noise(x, y, z) + 0.004 * (rand() - 0.5), p);
      break;
    }
    case 'boxes': {
      const R = rotation(rand);
      b.box((x, y, z) => [x * 0.8, y * 0.5, z * 0.6]);
      b.box((x, y, z) => { const [u, v, w] = R(x * 0.5, y * 0.7, z * 0.4); return [u + 0.5, v + 0.2, w + 0.1]; });
      break;
    }
    case 'blobs': {
      for (let i = 0; i < 4; i++) {
        const noise = sphereNoise(rand, 5, 3);
        const c: [number, number, number] = [(rand() - 0.5) * 0.9, (rand() - 0.5) * 0.9, (rand() - 0.5) * 0.9];
        const r0 = 0.45 + rand() * 0.2;
        b.sphere(3, (x, y, z) => r0 * (1 + 0.1 * noise(x, y, z)), c);
      }
      break;
    }
  }
  return b;
}

/** The stress mesh of this kind and seed, normalised into [-1, 1]^3 like every model. */
export function stressModel(kind: StressKind, seed = 1): Model {
  if (!(STRESS_KINDS as readonly string[]).includes(kind)) {
    throw new Error(`stress kind '${String(kind)}' must be one of ${STRESS_KINDS.join(', ')}`);
  }
  const b = build(kind, seededRandom(seed));
  return prepareModel(`stress:${kind}`, `stress:${kind}#${seed}`, { positions: b.positions, indices: b.indices });
}
