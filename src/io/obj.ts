// Wavefront OBJ: the geometry subset (v, vn, f). Texture coordinates, groups, materials,
// smoothing groups, lines, points and free-form surfaces are read past, not kept.
//
// Written here rather than with three's OBJLoader because a broken file must say where it
// is broken ("line 7: face refers to vertex 9 but only 4 exist"); OBJLoader turns a bad index
// into undefined coordinates (NaN positions) with no line to point at.
import type { RawGeometry } from '../core/mesh';
import { checkBudget, DEFAULT_MEMORY_BUDGET, meshLoadBytes } from './budget';
import { ModelLoadError, quote } from './errors';
import type { ParseOptions } from './parse-options';
import { LineReader, parseNumber, tokens } from './text';

const INDEX = /^-?\d+$/;

export function parseObj(file: string, bytes: Uint8Array, options: ParseOptions = {}): RawGeometry {
  const fail = (line: number, what: string): never => {
    throw new ModelLoadError(file, `line ${line}: ${what}`);
  };
  const v: number[] = [];
  const vn: number[] = [];
  // One entry per triangle corner: the OBJ position index and normal index (-1: none).
  const cornerV: number[] = [];
  const cornerN: number[] = [];
  const reader = new LineReader(bytes);
  const polygonV: number[] = [];
  const polygonN: number[] = [];

  for (;;) {
    let line = reader.read();
    if (line === null) break;
    const lineNo = reader.lineNumber;
    // A trailing backslash continues the statement on the next line (OBJ spec).
    while (line.endsWith('\\')) {
      const more: string | null = reader.read();
      line = line.slice(0, -1) + ' ' + (more ?? '');
      if (more === null) break;
    }
    const hash = line.indexOf('#');
    const t = tokens(hash >= 0 ? line.slice(0, hash) : line);
    if (t.length === 0) continue;
    switch (t[0]) {
      case 'v': {
        const n = v.length / 3 + 1; // OBJ counts from 1; messages use its numbering
        // Extra values (w, or the r g b some exporters append) are ignored.
        if (t.length < 4) fail(lineNo, `vertex ${n} has ${t.length - 1} coordinates, expected 3`);
        for (let a = 0; a < 3; a++) {
          const x = parseNumber(t[1 + a]);
          if (!Number.isFinite(x)) fail(lineNo, `vertex ${n} has an invalid ${'xyz'[a]} coordinate ${quote(t[1 + a])}`);
          v.push(x);
        }
        break;
      }
      case 'vn': {
        const n = vn.length / 3 + 1;
        if (t.length < 4) fail(lineNo, `normal ${n} has ${t.length - 1} components, expected 3`);
        for (let a = 0; a < 3; a++) {
          const x = parseNumber(t[1 + a]);
          if (!Number.isFinite(x)) fail(lineNo, `normal ${n} has an invalid ${'xyz'[a]} component ${quote(t[1 + a])}`);
          vn.push(x);
        }
        break;
      }
      case 'f': {
        if (t.length < 4) fail(lineNo, `face has ${t.length - 1} vertices, needs at least 3`);
        polygonV.length = 0;
        polygonN.length = 0;
        for (let i = 1; i < t.length; i++) {
          // Forms: v, v/vt, v/vt/vn, v//vn.
          const parts = t[i].split('/');
          if (parts.length > 3) fail(lineNo, `face vertex ${quote(t[i])} has more than 3 parts`);
          polygonV.push(resolve(parts[0], v.length / 3, 'vertex', lineNo, t[i]));
          polygonN.push(parts.length === 3 && parts[2] !== '' ? resolve(parts[2], vn.length / 3, 'normal', lineNo, t[i]) : -1);
        }
        // Fan triangulation, as three's OBJLoader and most exporters assume: exact for the
        // convex polygons OBJ files hold in practice; a concave polygon would need ear clipping.
        for (let i = 1; i + 1 < polygonV.length; i++) {
          cornerV.push(polygonV[0], polygonV[i], polygonV[i + 1]);
          cornerN.push(polygonN[0], polygonN[i], polygonN[i + 1]);
        }
        break;
      }
      default:
        break; // vt, o, g, s, usemtl, mtllib, l, p, curves: not geometry we draw
    }
  }

  if (cornerV.length === 0) {
    throw new ModelLoadError(file, `no faces (${v.length / 3} vertices; points and lines are not drawn)`);
  }
  // What was read is bounded by the text; the indexed mesh is next. At most one vertex per
  // position (more only where normals split one), so the position count is the estimate.
  const vertices = v.length / 3, triangles = cornerV.length / 3;
  checkBudget(file, meshLoadBytes(vertices, triangles), options.memoryBudget ?? DEFAULT_MEMORY_BUDGET, { vertices, triangles });
  return buildIndexed(v, vn, cornerV, cornerN);

  function resolve(token: string, count: number, kind: 'vertex' | 'normal', lineNo: number, whole: string): number {
    if (!INDEX.test(token)) return fail(lineNo, `face vertex ${quote(whole)} has an invalid ${kind} index ${quote(token)}`);
    const i = Number(token);
    // Positive indices count from 1; negative ones count back from the last element defined
    // so far (-1 is the latest), so they must be resolved while reading, not at the end.
    const r = i > 0 ? i - 1 : count + i;
    if (i === 0) fail(lineNo, `face refers to ${kind} 0, but OBJ indices start at 1`);
    if (r < 0 || r >= count) {
      fail(lineNo, `face refers to ${kind} ${i} but only ${count} exist${count === 1 ? 's' : ''}`);
    }
    return r;
  }
}

/**
 * One output vertex per distinct (position, normal) pair the faces use: OBJ indexes positions
 * and normals separately, GPUs take one index per vertex. Normals are kept only if every corner
 * has one; a file that gives normals to some faces only gets them all computed, because mixing
 * would split vertices along the boundary for no visible gain.
 */
function buildIndexed(v: number[], vn: number[], cornerV: number[], cornerN: number[]): RawGeometry {
  const allNormals = cornerN.every((n) => n >= 0);
  const vertexOf = new Map<number, number>();
  const positions: number[] = [];
  const normals: number[] = [];
  const indices = new Uint32Array(cornerV.length);
  const normalCount = vn.length / 3;
  for (let c = 0; c < cornerV.length; c++) {
    const pv = cornerV[c];
    const pn = allNormals ? cornerN[c] : 0;
    const key = pv * (normalCount + 1) + pn; // exact below 2^53 for any file under the size limit
    let out = vertexOf.get(key);
    if (out === undefined) {
      out = positions.length / 3;
      vertexOf.set(key, out);
      positions.push(v[pv * 3], v[pv * 3 + 1], v[pv * 3 + 2]);
      if (allNormals) normals.push(vn[pn * 3], vn[pn * 3 + 1], vn[pn * 3 + 2]);
    }
    indices[c] = out;
  }
  return allNormals
    ? { positions: Float32Array.from(positions), normals: Float32Array.from(normals), indices }
    : { positions: Float32Array.from(positions), indices };
}
