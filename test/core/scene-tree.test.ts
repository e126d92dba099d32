// Scene-scale octosort, core (issue 15): the partition's invariants, the back-to-front walk, and
// the CPU reference image of the assembly scene drawn in the tree's order.
import { mat4 } from 'gl-matrix';
import { describe, expect, it } from 'vitest';
import { cameraForView, seededRandom, testPathViews } from '../../src/core/view';
import { generateBuiltin } from '../../src/core/scenes/builtins';
import { assemblyScene } from '../../src/core/scenes/assembly-scene';
import { buildSceneTree, planScene, SCENE_CELL_ORDERS, scenePassOffset, sceneOrderIndices, scenePieceClipPlanes, scenePieceLayout, scenePieceOrderIndices, type SceneTree } from '../../src/core/scene-tree/index';
import { orbitCamera } from '../../src/core/camera';
import { Rasterizer } from '../../src/core/reference/rasterize';
import { mul4, transformPositions } from '../../src/core/reference/render';
import { pieceKeeps } from '../../src/core/split/piece-clip';
import { weldByPosition } from '../../src/core/split/bvh';
import { totalArea } from '../../src/core/split/index';
import { compareImages, coverageMask } from '../../src/core/metrics';
import { renderInOrder, renderReference, type ReferenceInput } from '../../src/core/reference/render';
import type { Mat4, Vec3 } from '../../src/core/vec';
import { insideViews } from '../../src/core/view';
import { sceneDrawRanks } from '../support/scene-draw-ranks';
import { crossingPairs } from '../support/crossing-pairs';

const sphere = generateBuiltin('sphere');
const bunny = generateBuiltin('bunny');
const place = (t: Vec3, s: number, rx = 0): Mat4 => {
  const m = mat4.fromTranslation(mat4.create(), t);
  mat4.rotateX(m, m, rx);
  return mat4.scale(m, m, [s, s, s]) as Mat4;
};
// A sphere with a bunny sunk into it and a second, smaller sphere through both.
const objects = [
  { mesh: sphere.mesh, modelMatrix: place([0, 0, 0], 1, 0.3) },
  { mesh: bunny.mesh, modelMatrix: place([0.6, 0.2, 0.1], 0.6) },
  { mesh: sphere.mesh, modelMatrix: place([-0.5, -0.4, 0.3], 0.5, 1.1) },
];
const tree = buildSceneTree(objects, { leafTriangles: 1500 });
const treeBoth = tree;

/** Per cell: the planes on its path, as [axis, k, side] (side -1: x <= k, +1: x >= k). */
function cellPaths(t: SceneTree): Array<Array<[number, number, number]>> {
  const out: Array<Array<[number, number, number]>> = [];
  const walk = (n: number, path: Array<[number, number, number]>): void => {
    const a = t.nodes.axis[n];
    if (a < 0) { out[t.nodes.low[n]] = path; return; }
    walk(t.nodes.low[n], [...path, [a, t.nodes.split[n], -1]]);
    walk(t.nodes.high[n], [...path, [a, t.nodes.split[n], 1]]);
  };
  walk(0, []);
  return out;
}

function worldArea(objs: typeof objects): number {
  let sum = 0;
  for (const o of objs) {
    const p = o.mesh.positions, w = new Float32Array(p.length), m = o.modelMatrix;
    for (let v = 0; v < p.length; v += 3) {
      for (let r = 0; r < 3; r++) w[v + r] = m[r] * p[v] + m[4 + r] * p[v + 1] + m[8 + r] * p[v + 2] + m[12 + r];
    }
    sum += totalArea(w, o.mesh.indices);
  }
  return sum;
}

/**
 * Pairs drawn in the wrong order: cell a drawn before cell b although a lies on the camera's
 * side of the plane that separates them (the first plane where their paths part).
 */
function orderViolations(paths: Array<Array<[number, number, number]>>, order: ArrayLike<number>, count: number, eye: ArrayLike<number>): number {
  let bad = 0;
  for (let i = 0; i < count; i++) {
    for (let j = i + 1; j < count; j++) {
      const pa = paths[order[i]], pb = paths[order[j]];
      let d = 0;
      while (pa[d][2] === pb[d][2]) d++;
      const [axis, k, sideA] = pa[d];
      const cameraSide = eye[axis] > k ? 1 : eye[axis] < k ? -1 : 0;
      if (cameraSide !== 0 && sideA === cameraSide) bad++;
    }
  }
  return bad;
}

describe('scene tree: the partition', () => {
  it('splits into several cells, and the cells hold every triangle exactly once', () => {
    expect(tree.cells.length).toBeGreaterThan(4);
    let next = 0;
    for (const c of tree.cells) {
      expect(c.first).toBe(next);
      next += c.count;
    }
    expect(next).toBe(tree.triangleCount);
    expect(tree.report.trianglesCut).toBeGreaterThan(0);
  });

  it('no triangle crosses a plane of its cell (exactly, in the float32 positions drawn)', () => {
    const paths = cellPaths(tree);
    let crossings = 0;
    tree.cells.forEach((c, ci) => {
      for (let t = c.first; t < c.first + c.count; t++) {
        for (let i = 0; i < 3; i++) {
          const v = tree.indices[t * 3 + i];
          for (const [axis, k, side] of paths[ci]) if (side * (tree.positions[v * 3 + axis] - k) < 0) crossings++;
        }
      }
    });
    expect(crossings).toBe(0);
  });

  it('keeps the surface: total area to 1e-6', () => {
    const before = worldArea(objects);
    const after = totalArea(tree.positions, tree.indices);
    expect(Math.abs(after - before) / before).toBeLessThan(1e-6);
  });

  it('cuts conformingly: a closed mesh stays closed, along edges in a splitting plane too', () => {
    const closed = buildSceneTree([objects[0]], { leafTriangles: 800, prepare: 'none' });
    expect(closed.report.trianglesCut).toBeGreaterThan(0);
    const planes: Array<[number, number]> = [];
    for (let n = 0; n < closed.nodes.axis.length; n++) if (closed.nodes.axis[n] >= 0) planes.push([closed.nodes.axis[n], closed.nodes.split[n]]);
    const edgeUse = (p: Float32Array, ix: Uint32Array): Map<string, { n: number; inPlane: boolean }> => {
      const canon = weldByPosition(p);
      const m = new Map<string, { n: number; inPlane: boolean }>();
      for (let t = 0; t < ix.length; t += 3) {
        for (let k = 0; k < 3; k++) {
          const va = ix[t + k], vb = ix[t + (k + 1) % 3];
          const a = canon[va], b = canon[vb];
          const key = a < b ? `${a},${b}` : `${b},${a}`;
          const inPlane = planes.some(([axis, s]) => p[va * 3 + axis] === s && p[vb * 3 + axis] === s);
          const e = m.get(key) ?? { n: 0, inPlane };
          e.n++;
          m.set(key, e);
        }
      }
      return m;
    };
    const open = (m: Map<string, { n: number; inPlane: boolean }>, inPlane: boolean) => [...m.values()].filter((e) => e.n !== 2 && e.inPlane === inPlane).length;
    // The input sphere is closed by position; so must the cut one be, both for edges off the
    // planes and for edges in a plane (shared by cells on both sides, cut by a later plane on
    // one side only: conformCuts gives the other side the points).
    const input = edgeUse(sphere.mesh.positions, sphere.mesh.indices);
    expect(open(input, false) + open(input, true)).toBe(0);
    const cut = edgeUse(closed.positions, closed.indices);
    expect(open(cut, false)).toBe(0);
    expect(open(cut, true)).toBe(0);
  });

  it('tags every vertex with its object and keeps the object space positions of uncut vertices', () => {
    const objectsSeen = new Set(tree.objectIds);
    expect([...objectsSeen].sort()).toEqual([0, 1, 2]);
    // A vertex's model-space position maps to its world position by its object's matrix.
    let worst = 0;
    for (let v = 0; v < tree.vertexCount; v += 7) {
      const m = objects[tree.objectIds[v]].modelMatrix;
      const x = tree.modelPositions[v * 3], y = tree.modelPositions[v * 3 + 1], z = tree.modelPositions[v * 3 + 2];
      for (let r = 0; r < 3; r++) worst = Math.max(worst, Math.abs(m[r] * x + m[4 + r] * y + m[8 + r] * z + m[12 + r] - tree.positions[v * 3 + r]));
    }
    expect(worst).toBeLessThan(1e-5);
  });

  it('lays every cell out as 26 orders, each a permutation of the cell\'s triangles', () => {
    const data = sceneOrderIndices(tree);
    expect(data.length).toBe(26 * 3 * tree.triangleCount);
    const c = tree.cells[1];
    const own = new Set<string>();
    for (let t = c.first; t < c.first + c.count; t++) own.add(Array.from(tree.indices.subarray(t * 3, t * 3 + 3)).join(','));
    for (const order of [0, 7, 8, 25]) {
      const at = scenePassOffset(c, { octant: order, first: 0, count: c.count });
      const seen = new Set<string>();
      for (let r = 0; r < c.count; r++) seen.add(Array.from(data.subarray(at + r * 3, at + r * 3 + 3)).join(','));
      expect(seen).toEqual(own);
    }
  });

  it('rejects a bad leaf size', () => {
    expect(() => buildSceneTree(objects, { leafTriangles: 0 })).toThrow(/leafTriangles/);
  });
});

describe('scene tree: the frame plan', () => {
  const paths = cellPaths(tree);
  const vp = (eye: Vec3, target: Vec3): Float32Array => {
    const view = mat4.lookAt(mat4.create(), eye, target, [0, 1, 0]);
    const proj = mat4.perspective(mat4.create(), Math.PI / 3, 1, 0.01, 100);
    return mat4.multiply(mat4.create(), proj, view) as Float32Array;
  };

  it('orders the cells back to front for random cameras, inside and outside (checked against the planes)', () => {
    const rand = seededRandom(7);
    let drawn = 0, inside = 0;
    for (let k = 0; k < 60; k++) {
      const r = k % 2 ? 0.8 : 4;
      const eye: Vec3 = [(rand() * 2 - 1) * r, (rand() * 2 - 1) * r, (rand() * 2 - 1) * r];
      const plan = planScene(tree, { camera: eye, viewProjection: vp(eye, [0, 0, 0]), options: { cullByBounds: true, cullByFrustum: false, rangeLimit: true } });
      expect(plan.count).toBe(tree.cells.length);
      expect(orderViolations(paths, plan.cells, plan.count, eye)).toBe(0);
      // The camera's own cell comes last.
      expect(plan.cells[plan.count - 1]).toBe(plan.cameraCell);
      if (plan.clippedCells > 0) inside++;
      drawn += plan.count;
    }
    expect(drawn).toBeGreaterThan(0);
    expect(inside).toBeGreaterThan(0);
  });

  it('the check fails when one plane\'s side is reversed in the walk', () => {
    // The root's children swapped: the walk then draws the camera's half first at the root.
    const low = tree.nodes.low.slice(), high = tree.nodes.high.slice();
    low[0] = tree.nodes.high[0];
    high[0] = tree.nodes.low[0];
    const reversed: SceneTree = { ...tree, nodes: { ...tree.nodes, low, high } };
    const eye: Vec3 = [3, 2.5, 3.5];
    const plan = planScene(reversed, { camera: eye, viewProjection: vp(eye, [0, 0, 0]) });
    expect(orderViolations(paths, plan.cells, plan.count, eye)).toBeGreaterThan(0);
  });

  it('culls cells outside the frustum and gives only the camera\'s cell octant passes from inside', () => {
    const eye: Vec3 = [0.05, 0.1, 0.02];
    const plan = planScene(tree, { camera: eye, viewProjection: vp(eye, [1, 0.2, 0]) });
    expect(plan.culledCells).toBeGreaterThan(0);
    expect(plan.count + plan.culledCells).toBe(tree.cells.length);
    const clipped = Array.from(plan.cells.subarray(0, plan.count)).filter((c) => plan.clipped[c]);
    expect(clipped).toContain(plan.cameraCell);
    for (let i = 0; i < plan.count; i++) {
      const c = plan.cells[i];
      if (!plan.clipped[c]) expect(plan.plans[c].passes.length).toBe(1);
    }
  });
});

const assemblyInput = assemblyScene({ sponge: generateBuiltin('sponge'), sphere, teapot: generateBuiltin('teapot'), bunny });
const assemblyObjects = assemblyInput.objects.map((o) => ({ mesh: o.model.mesh, modelMatrix: o.modelMatrix }));
// The two intersection cuts: conforming (both triangles of a pair; raster=retess) and one-sided
// (raster=neutral, octosort:scope=scene's default).
const assemblies = {
  both: buildSceneTree(assemblyObjects),
  one: buildSceneTree(assemblyObjects, { cutSides: 'one' }),
} as const;

describe.each(['both', 'one'] as const)('scene tree: the assembly scene against the exact reference (CPU), cutSides %s', (cutSides) => {
  const scene = assemblyInput;
  const assembly = assemblies[cutSides];
  const size = 96;
  const identity = mat4.create() as Mat4;
  const mesh = { positions: assembly.positions, normals: assembly.normals, indices: assembly.indices, bounds: assembly.bounds };

  it('drawn cell by cell in tree order it matches the exact image; by object centres it does not', () => {
    const view = testPathViews(24)[5];
    const cam = cameraForView(view, scene.radius, 1);
    const vpm = mat4.multiply(mat4.create(), cam.projection, cam.view);
    const plan = planScene(assembly, { camera: cam.eye, viewProjection: vpm });
    // An outside view: every cell one plain range (what the CPU can draw in order as the GPU does).
    expect(plan.clippedCells).toBe(0);
    const data = sceneOrderIndices(assembly);
    const drawn: number[] = [];
    for (let i = 0; i < plan.count; i++) {
      const c = assembly.cells[plan.cells[i]];
      for (const pass of plan.plans[plan.cells[i]].passes) {
        const at = scenePassOffset(c, pass);
        for (let j = 0; j < pass.count * 3; j++) drawn.push(data[at + j]);
      }
    }
    // Object order: objects by centre distance, far first, each with its triangles sorted by
    // centroid distance (the best any per-object order can do).
    const byObject: number[][] = scene.objects.map(() => []);
    for (let t = 0; t < assembly.triangleCount; t++) byObject[assembly.objectIds[assembly.indices[t * 3]]].push(t);
    const dist = (t: number): number => {
      let d = 0;
      for (let a = 0; a < 3; a++) {
        let s = 0;
        for (let i = 0; i < 3; i++) s += assembly.positions[assembly.indices[t * 3 + i] * 3 + a] / 3;
        d += (s - cam.eye[a]) ** 2;
      }
      return d;
    };
    const centre = (k: number): number => Math.hypot(...[12, 13, 14].map((i, a) => scene.objects[k].modelMatrix[i] - cam.eye[a]));
    const objectOrder: number[] = [];
    for (const k of scene.objects.map((_, k) => k).sort((a, b) => centre(b) - centre(a) || a - b)) {
      for (const t of byObject[k].sort((a, b) => dist(b) - dist(a))) objectOrder.push(...assembly.indices.subarray(t * 3, t * 3 + 3));
    }
    const input = (indices: number[] | Uint32Array): ReferenceInput => ({
      objects: [{ model: { mesh }, modelMatrix: identity }], view: cam.view, projection: cam.projection,
      width: size, height: size, alpha: 0.5, background: [0, 0, 0], order: { indices: [indices] }, subpixelBits: 4,
    });
    const exact = renderReference(input(assembly.indices));
    const sceneImage = renderInOrder(input(drawn));
    const objectImage = renderInOrder(input(objectOrder));
    const mask = coverageMask([exact], [0, 0, 0]);
    const sceneError = compareImages(exact, sceneImage, mask);
    const objectError = compareImages(exact, objectImage, mask);
    expect(drawn.length).toBe(assembly.indices.length);
    // Within 1/255 on at least 99.9% of the covered pixels; the object order visibly wrong.
    expect(sceneError.pctOver2).toBeLessThan(0.1);
    expect(objectError.pctOver8).toBeGreaterThan(1);
  });

  it('from inside, every fragment is drawn once and no two are out of order across cells or across passes of a cell', () => {
    // An inside view of the bunny where the camera's cell and its neighbours are clipped and
    // farther cells plain (insideViews(scene, 8, 11)[6], the worst of the 8 against peel).
    const view = insideViews(scene, 8, 11)[6];
    const cam = cameraForView(view, scene.radius, 1);
    const vpm = mat4.multiply(mat4.create(), cam.projection, cam.view);
    const plan = planScene(assembly, { camera: cam.eye, viewProjection: vpm });
    expect(plan.clippedCells).toBeGreaterThan(1);
    expect(plan.clippedCells).toBeLessThan(plan.count);
    const r = sceneDrawRanks(assembly, plan, cam.eye, vpm, size);
    expect(r.covered).toBe(size * size);
    expect(r.notDrawn).toBe(0);
    // The cell walk and the per-cell passes (octants clipped at the eye, outside orders for the
    // region the eye is in) are exact: what is left is the fixed orders' centroid key within one
    // pass (see docs/notes/issue-15.md), which this view does show.
    expect(r.crossCell).toBe(0);
    expect(r.crossPass).toBe(0);
    expect(r.samePass).toBeGreaterThan(0);
  });
});

describe('scene tree: the one-sided intersection cut (cutSides one, for raster-neutral drawing)', () => {
  const { both, one } = assemblies;
  const size = (t: SceneTree): number => Math.hypot(...[0, 1, 2].map((a) => t.bounds.max[a] - t.bounds.min[a]));

  it('leaves no two triangles of the scene crossing, as the conforming cut does; the uncut scene has crossing pairs', () => {
    // 1e-6 of the scene's size: above the float32 rounding of the cut points, far below a real crossing.
    const tolerance = 1e-6 * size(one);
    const uncut = crossingPairs(one.original.positions, one.original.indices, tolerance);
    expect(uncut.crossing).toBeGreaterThan(1000);
    for (const t of [one, both]) {
      const after = crossingPairs(t.positions, t.indices, tolerance);
      expect(after.crossing, `deepest ${after.deepest}`).toBe(0);
    }
  });

  it('makes fewer triangles than the conforming cut, at the intersections and after the plane cuts', () => {
    expect(one.report.intersectingPairs).toBe(both.report.intersectingPairs);
    const added = (t: SceneTree): number => t.report.afterIntersections - t.report.sourceTriangles;
    expect(added(one)).toBeGreaterThan(0);
    // One triangle of each pair instead of two: well under the conforming cut's count.
    expect(added(one)).toBeLessThan(0.7 * added(both));
    expect(one.triangleCount).toBeLessThan(both.triangleCount);
    // What a frame submits (the plan), on a Test-path view and an inside view.
    for (const view of [testPathViews(24)[5], insideViews(assemblyInput, 4, 3)[3]]) {
      const cam = cameraForView(view, assemblyInput.radius, 1);
      const vp = mat4.multiply(mat4.create(), cam.projection, cam.view);
      const submitted = (t: SceneTree): number => planScene(t, { camera: cam.eye, viewProjection: vp }).trianglesSubmitted;
      expect(submitted(one)).toBeGreaterThan(0);
      expect(submitted(one), view.kind).toBeLessThan(submitted(both));
    }
    console.log(`[scene cutSides] assembly ${one.report.sourceTriangles} triangles: after intersections both ${both.report.afterIntersections}, one ${one.report.afterIntersections}; ` +
      `after the plane cuts both ${both.triangleCount} (${both.cells.length} cells), one ${one.triangleCount} (${one.cells.length} cells)`);
  });

  it('keeps the partition\'s invariants: each triangle in one cell, no triangle across its cell\'s planes, the area', () => {
    let next = 0;
    for (const c of one.cells) {
      expect(c.first).toBe(next);
      next += c.count;
    }
    expect(next).toBe(one.triangleCount);
    const paths = cellPaths(one);
    let crossings = 0;
    one.cells.forEach((c, ci) => {
      for (let t = c.first; t < c.first + c.count; t++) {
        for (let i = 0; i < 3; i++) {
          const v = one.indices[t * 3 + i];
          for (const [axis, k, side] of paths[ci]) if (side * (one.positions[v * 3 + axis] - k) < 0) crossings++;
        }
      }
    });
    expect(crossings).toBe(0);
    const before = totalArea(one.original.positions, one.original.indices);
    expect(Math.abs(totalArea(one.positions, one.indices) - before) / before).toBeLessThan(1e-6);
  });

  it('rejects a bad cutSides', () => {
    expect(() => buildSceneTree([objects[0]], { cutSides: 'three' as 'one' })).toThrow(/cutSides 'three' must be both or one/);
  });
});

describe.each(['both', 'one'] as const)('scene tree: raster-neutral drawing of the cut scene (count shading, 4 sub-pixel bits), cutSides %s', (cutSides) => {
  const tree = cutSides === 'one' ? buildSceneTree(objects, { leafTriangles: 1500, cutSides }) : treeBoth;
  // The scene drawn uncut, the cut scene drawn as it is, and the cut scene drawn as pieces of
  // its source triangles (scenePieceClipPlanes: the split's fragment tests, from the reference
  // coordinates the intersection split and the plane cuts exported), rasterised by the
  // reference rasteriser as SwiftShader does (4 sub-pixel bits). Views around the scene, so
  // the plane cuts and the intersection cuts end on contours.
  const SIZE = 128;
  const VIEWS = [[20, 25], [110, -30], [200, 50], [290, 10], [0, 89]] as const;
  const planes = scenePieceClipPlanes(tree);
  const o = tree.original;
  const clipOf = (positions: Float32Array, yaw: number, pitch: number): Float64Array => {
    const cam = orbitCamera({ yaw, pitch, distance: 4 }, 1, 2);
    return transformPositions(mul4(cam.projection, cam.view), positions);
  };
  const counts = (positions: Float32Array, indices: Uint32Array, yaw: number, pitch: number): Uint32Array => {
    const c = new Uint32Array(SIZE * SIZE);
    const colour = new Float32Array((positions.length / 3) * 4).fill(1);
    new Rasterizer(SIZE, SIZE, { push: (px) => { c[px]++; } }, 4).drawTriangles(clipOf(positions, yaw, pitch), colour, indices);
    return c;
  };
  const differing = (a: Uint32Array, b: Uint32Array): number => a.reduce((n, x, i) => n + (x !== b[i] ? 1 : 0), 0);

  it('every source fragment is kept by exactly one piece, and the coverage is the uncut scene\'s pixel for pixel', () => {
    expect(tree.triangleCount).toBeGreaterThan(o.indices.length / 3);
    expect(tree.source.length).toBe(tree.triangleCount);
    // Pieces by source; each source rasterised once with its reference coordinates as colour.
    const pieces: number[][] = Array.from({ length: o.indices.length / 3 }, () => []);
    for (let t = 0; t < tree.triangleCount; t++) pieces[tree.source[t]].push(t);
    const basis = new Float32Array(o.positions.length / 3 * 4);
    let retessDiffers = 0, fragments = 0, rasterised = 0;
    for (const [yaw, pitch] of VIEWS) {
      const truth = counts(o.positions, o.indices, yaw, pitch);
      const clip = clipOf(o.positions, yaw, pitch);
      const c = new Uint32Array(SIZE * SIZE);
      let current: number[] = [], notOne = 0;
      const ras = new Rasterizer(SIZE, SIZE, {
        push: (px, _d, _r, u, v) => {
          let keep = 0;
          for (const t of current) if (pieceKeeps(planes, t, u, v)) keep++;
          if (keep !== 1) notOne++;
          c[px] += keep;
          fragments++;
          rasterised += current.length;
        },
      }, 4);
      for (let s = 0; s < pieces.length; s++) {
        current = pieces[s];
        if (!current.length) continue;
        // Corner k gets colour (1,0,0), (0,1,0), (0,0,1): (g, b) interpolate to (u, v).
        const [a, b, d] = [o.indices[s * 3], o.indices[s * 3 + 1], o.indices[s * 3 + 2]];
        basis.fill(0, a * 4, a * 4 + 4); basis.fill(0, b * 4, b * 4 + 4); basis.fill(0, d * 4, d * 4 + 4);
        basis[a * 4] = 1; basis[b * 4 + 1] = 1; basis[d * 4 + 2] = 1;
        basis[a * 4 + 3] = basis[b * 4 + 3] = basis[d * 4 + 3] = 1;
        ras.triangle(clip, basis, a, b, d);
      }
      expect(notOne, `${yaw}/${pitch}: source fragments not kept by exactly one piece`).toBe(0);
      expect(differing(c, truth), `${yaw}/${pitch}: raster-neutral coverage against the uncut scene`).toBe(0);
      retessDiffers += differing(counts(tree.positions, tree.indices, yaw, pitch), truth);
    }
    expect(fragments).toBeGreaterThan(20000);
    // What raster-neutral drawing costs: each source is rasterised once per piece.
    console.log(`[scene raster-neutral] ${o.indices.length / 3} -> ${tree.triangleCount} triangles; fragments rasterised ${(rasterised / fragments).toFixed(3)}x the uncut scene's; ` +
      `re-tessellated drawing differs in ${retessDiffers} pixel counts over ${VIEWS.length} views, raster-neutral in 0`);
    // The cut scene drawn as it is does NOT cover what the uncut scene covers (so the check can fail).
    expect(retessDiffers).toBeGreaterThan(0);
  });

  it('lays the piece orders out as the scene\'s: the same triangles at the same places, as the piece stream draws them', () => {
    const layout = scenePieceLayout(tree);
    const retess = sceneOrderIndices(tree), neutral = scenePieceOrderIndices(tree, layout);
    expect(neutral.length).toBe(retess.length);
    // Some triangles are cut pieces (own 3 vertices), the rest their source whole (shared).
    expect(layout.pieceCount).toBeGreaterThan(0);
    expect(layout.pieceCount).toBeLessThan(tree.triangleCount);
    const pieceTriangle = new Int32Array(layout.pieceCount);
    layout.piece.forEach((p, t) => { if (p >= 0) pieceTriangle[p] = t; });
    const originalOf = new Int32Array(layout.vertexCount).fill(-1);
    layout.shared.forEach((w, v) => { if (w >= 0) originalOf[w] = v; });
    const P = tree.positions, O = tree.original.positions;
    let bad = 0;
    for (let i = 0; i < neutral.length; i += 3) {
      const v0 = neutral[i];
      if (v0 < 3 * layout.pieceCount) {
        // A cut piece: its 3 own vertices, and the scene order's triangle there.
        const t = pieceTriangle[v0 / 3];
        if (v0 % 3 !== 0 || neutral[i + 1] !== v0 + 1 || neutral[i + 2] !== v0 + 2) bad++;
        else if (tree.indices[t * 3] !== retess[i] || tree.indices[t * 3 + 1] !== retess[i + 1] || tree.indices[t * 3 + 2] !== retess[i + 2]) bad++;
        continue;
      }
      // A whole source: shared vertices at the very positions of the scene order's triangle
      // (its corners maybe rotated: the intersection split may re-emit a triangle whole from
      // another corner; the source's own order is drawn, as `none` draws it).
      const same = (w: number, r: number): boolean => {
        const v = originalOf[w];
        // To 1e-6: the intersection split hands back a few uncut vertices re-rounded (2.9e-17 -> 0).
        return w >= 3 * layout.pieceCount && v >= 0 && [0, 1, 2].every((i) => Math.abs(O[v * 3 + i] - P[r * 3 + i]) <= 1e-6);
      };
      if (![0, 1, 2].some((rot) => [0, 1, 2].every((k) => same(neutral[i + k], retess[i + (k + rot) % 3])))) {
        bad++;
      }
    }
    expect(bad, 'entries that are not the scene order\'s triangle as the piece stream draws it').toBe(0);
    // Each order lists every cut piece of its cell once.
    let notPermutation = 0;
    const seen = new Int32Array(layout.pieceCount).fill(-1);
    let serial = 0;
    for (const c of tree.cells) {
      let pieces = 0;
      for (let t = c.first; t < c.first + c.count; t++) if (layout.piece[t] >= 0) pieces++;
      for (let k = 0; k < SCENE_CELL_ORDERS; k++, serial++) {
        const from = scenePassOffset(c, { octant: k, first: 0, count: 0 });
        let listed = 0;
        for (let r = 0; r < c.count; r++) {
          const v0 = neutral[from + r * 3];
          if (v0 >= 3 * layout.pieceCount) continue;
          const t = pieceTriangle[v0 / 3];
          if (t < c.first || t >= c.first + c.count || seen[v0 / 3] === serial) notPermutation++;
          seen[v0 / 3] = serial;
          listed++;
        }
        if (listed !== pieces) notPermutation++;
      }
    }
    expect(notPermutation).toBe(0);
  });
});

describe('scene tree: the sweep rule (default)', () => {
  it('splits two separate parts at the gap between them: no triangle cut, where the centroid quantiles cut', () => {
    // Two spheres side by side, one leaf each: the one plane needed lies in the gap. Unequal
    // sizes, so the centroid quantiles of 'fewest-cuts' fall inside the larger sphere.
    const parts = [
      { mesh: sphere.mesh, modelMatrix: place([-1.2, 0, 0], 1) },
      { mesh: sphere.mesh, modelMatrix: place([0.9, 0.1, 0], 0.5) },
      { mesh: sphere.mesh, modelMatrix: place([-1.2, 2.4, 0], 1) },
    ];
    const leafTriangles = (sphere.mesh.indices.length / 3) * 2;
    const sweep = buildSceneTree(parts, { leafTriangles, prepare: 'none' });
    expect(sweep.cells.length).toBeGreaterThan(1);
    expect(sweep.report.trianglesCut).toBe(0);
    expect(sweep.triangleCount).toBe((sphere.mesh.indices.length / 3) * 3);
    expect(buildSceneTree(parts, { leafTriangles, prepare: 'none', rule: 'fewest-cuts' }).report.trianglesCut).toBeGreaterThan(0);
  });

  it('rejects a bad balance weight or side bound', () => {
    expect(() => buildSceneTree(objects, { balanceWeight: -1 })).toThrow(/balanceWeight/);
    expect(() => buildSceneTree(objects, { minSide: 0.5 })).toThrow(/minSide/);
  });
});
