// STL, ASCII and binary. Both are triangle soups; the corners are welded into an indexed mesh
// by position alone.
//
// Facet normals are not used: many exporters write 0 0 0 or normals that disagree with the
// vertex winding (the winding is what the renderer culls and shades by), and keying the weld
// on per-facet normals would leave every triangle with its own three vertices. prepareModel
// computes smooth vertex normals from the welded mesh instead.
//
// Written here rather than with three's STLLoader because that loader decides ASCII vs
// binary by whether the size matches exactly, so a truncated binary file is parsed as text
// and yields an empty mesh instead of "declares 1000 triangles but holds 12".
import type { RawGeometry } from '../core/mesh';
import { weldSoup } from '../core/weld';
import { checkBudget, DEFAULT_MEMORY_BUDGET, meshLoadBytes, weldBytes } from './budget';
import { ModelLoadError, quote } from './errors';
import type { ParseOptions } from './parse-options';
import { LineReader, parseNumber, startsWithAscii, tokens } from './text';

const HEADER = 80;
const RECORD = 50; // normal (12) + 3 vertices (36) + attribute byte count (2)

export function parseStl(file: string, bytes: Uint8Array, options: ParseOptions = {}): RawGeometry {
  const budget = options.memoryBudget ?? DEFAULT_MEMORY_BUDGET;
  const soup = isAsciiStl(bytes) ? readAscii(file, bytes, budget) : readBinary(file, bytes, budget);
  if (soup.length === 0) throw new ModelLoadError(file, 'STL holds no triangles');
  const welded = weldSoup({ positions: soup });
  return { positions: welded.positions, indices: welded.indices };
}

/**
 * ASCII STL starts with "solid", but so do the 80-byte headers of some binary exporters
 * (SolidWorks writes "solid <name>" there). A file is binary if its size is exactly what its
 * triangle count says; otherwise it is ASCII if it starts with "solid" and its first bytes
 * are text (a binary header followed by float data has control bytes early on).
 */
function isAsciiStl(bytes: Uint8Array): boolean {
  if (bytes.length >= HEADER + 4) {
    const count = new DataView(bytes.buffer, bytes.byteOffset + HEADER, 4).getUint32(0, true);
    if (HEADER + 4 + count * RECORD === bytes.length) return false;
  }
  let start = 0;
  while (start < bytes.length && start < 256 && isSpace(bytes[start])) start++;
  if (!startsWithAscii(bytes, 'solid', start)) return false;
  const probe = Math.min(bytes.length, 512);
  for (let i = 0; i < probe; i++) {
    const b = bytes[i];
    if (b < 32 && !isSpace(b)) return false;
  }
  return true;
}

function isSpace(b: number): boolean {
  return b === 32 || b === 9 || b === 10 || b === 13 || b === 12 || b === 11;
}

/**
 * Checked as soon as the triangle count is known: the soup (36 bytes per triangle), the weld
 * and the welded mesh, with about one vertex per two triangles (closed meshes; Euler).
 */
function checkStlBudget(file: string, triangles: number, budget: number): void {
  const vertices = Math.ceil(triangles / 2);
  checkBudget(file, triangles * 36 + weldBytes(triangles) + meshLoadBytes(vertices, triangles), budget, { vertices, triangles });
}

function readBinary(file: string, bytes: Uint8Array, budget: number): Float32Array {
  if (bytes.length < HEADER + 4) {
    throw new ModelLoadError(file, `binary STL is ${bytes.length} bytes, shorter than its 84-byte header`);
  }
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const declared = view.getUint32(HEADER, true);
  const held = Math.floor((bytes.length - HEADER - 4) / RECORD);
  // Fewer records than declared is truncation. More bytes than declared is tolerated (some
  // writers pad the file); only the declared triangles are read.
  if (held < declared) {
    throw new ModelLoadError(file, `binary STL declares ${declared} triangles but holds ${held}`);
  }
  checkStlBudget(file, declared, budget);
  const out = new Float32Array(declared * 9);
  for (let t = 0; t < declared; t++) {
    const base = HEADER + 4 + t * RECORD + 12; // skip the facet normal
    for (let k = 0; k < 9; k++) out[t * 9 + k] = view.getFloat32(base + k * 4, true);
  }
  for (let i = 0; i < out.length; i++) {
    if (!Number.isFinite(out[i])) {
      const t = Math.floor(i / 9);
      throw new ModelLoadError(file, `binary STL triangle ${t} has a non-finite coordinate (${out[i]})`);
    }
  }
  return out;
}

function readAscii(file: string, bytes: Uint8Array, budget: number): Float32Array {
  const out: number[] = [];
  const reader = new LineReader(bytes);
  const loop: number[] = [];
  let facetLine = 0; // line of the open 'facet', 0 when outside one
  for (;;) {
    const line = reader.read();
    if (line === null) break;
    const lineNo = reader.lineNumber;
    const t = tokens(line);
    if (t.length === 0) continue;
    switch (t[0].toLowerCase()) {
      case 'facet':
        if (facetLine) throw new ModelLoadError(file, `line ${lineNo}: 'facet' inside the facet opened at line ${facetLine}`);
        facetLine = lineNo;
        loop.length = 0;
        break;
      case 'vertex': {
        if (!facetLine) throw new ModelLoadError(file, `line ${lineNo}: 'vertex' outside a facet`);
        if (t.length < 4) throw new ModelLoadError(file, `line ${lineNo}: vertex has ${t.length - 1} coordinates, expected 3`);
        for (let a = 0; a < 3; a++) {
          const x = parseNumber(t[1 + a]);
          if (!Number.isFinite(x)) {
            throw new ModelLoadError(file, `line ${lineNo}: vertex has an invalid ${'xyz'[a]} coordinate ${quote(t[1 + a])}`);
          }
          loop.push(x);
        }
        break;
      }
      case 'endfacet': {
        if (!facetLine) throw new ModelLoadError(file, `line ${lineNo}: 'endfacet' without 'facet'`);
        const n = loop.length / 3;
        if (n < 3) throw new ModelLoadError(file, `line ${lineNo}: facet has ${n} vertices, needs 3`);
        // The format says 3; a few writers emit planar polygons, which a fan triangulates.
        for (let i = 1; i + 1 < n; i++) {
          for (const k of [0, i, i + 1]) out.push(loop[k * 3], loop[k * 3 + 1], loop[k * 3 + 2]);
        }
        facetLine = 0;
        break;
      }
      default:
        break; // solid, outer loop, endloop, endsolid: structure only
    }
  }
  if (facetLine) {
    throw new ModelLoadError(file, `unexpected end of file inside the facet opened at line ${facetLine}`);
  }
  // The text bounds what was read so far (1 GiB of text is at most 7M triangles); the weld is next.
  checkStlBudget(file, out.length / 9, budget);
  return Float32Array.from(out);
}
