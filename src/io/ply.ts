// PLY (Stanford polygon format): ascii, binary_little_endian and binary_big_endian.
//
// Written here rather than with three's PLYLoader because that loader has no 'tristrips'
// element (which the Stanford scans and many range-scan tools write), and because on a
// truncated binary body it throws a bare RangeError from DataView with no row to point at.
//
// Kept: 'vertex' (x, y, z; nx, ny, nz when all three exist), 'face' (a 'vertex_indices' or
// 'vertex_index' list, polygons fan-triangulated), 'tristrips' (a 'vertex_indices' list in
// which -1 ends one strip and starts the next). Every other element is read past.
// Rows are numbered from 0, as PLY's own vertex references are.
import type { RawGeometry } from '../core/mesh';
import { checkBudget, DEFAULT_MEMORY_BUDGET, meshLoadBytes } from './budget';
import { ModelLoadError, quote, quoteList } from './errors';
import type { ParseOptions } from './parse-options';
import { LineReader, parseNumber, startsWithAscii, tokens } from './text';

type ScalarType = 'int8' | 'uint8' | 'int16' | 'uint16' | 'int32' | 'uint32' | 'float32' | 'float64';

const TYPE_NAMES: Record<string, ScalarType> = {
  char: 'int8', int8: 'int8', uchar: 'uint8', uint8: 'uint8',
  short: 'int16', int16: 'int16', ushort: 'uint16', uint16: 'uint16',
  int: 'int32', int32: 'int32', uint: 'uint32', uint32: 'uint32',
  float: 'float32', float32: 'float32', double: 'float64', float64: 'float64',
};

/** The scalar type a header names; own keys only, so 'toString' or '__proto__' is no type. */
function typeNamed(name: string | undefined): ScalarType | undefined {
  return name !== undefined && Object.hasOwn(TYPE_NAMES, name) ? TYPE_NAMES[name] : undefined;
}

const TYPE_BYTES: Record<ScalarType, number> = {
  int8: 1, uint8: 1, int16: 2, uint16: 2, int32: 4, uint32: 4, float32: 4, float64: 8,
};

interface Property {
  readonly name: string;
  readonly type: ScalarType;
  /** Set for list properties: the type of the leading item count. */
  readonly countType?: ScalarType;
}

interface Element {
  readonly name: string;
  readonly count: number;
  readonly properties: Property[];
}

type Format = 'ascii' | 'binary_little_endian' | 'binary_big_endian';

interface Header {
  readonly format: Format;
  readonly elements: Element[];
  readonly bodyStart: number;
}

/** Thrown by a value source when the body ends; turned into a message naming the row. */
class EndOfData {}

interface ValueSource {
  /** The next value of that type; throws EndOfData at the end of the body. */
  read(type: ScalarType): number;
  /** Bytes left in the body (an upper bound on what any count can still hold). */
  remaining(): number;
}

export function parsePly(file: string, bytes: Uint8Array, options: ParseOptions = {}): RawGeometry {
  const header = readHeader(file, bytes);
  const source = header.format === 'ascii'
    ? new AsciiSource(file, bytes, header.bodyStart, countLines(bytes, header.bodyStart))
    : new BinarySource(bytes, header.bodyStart, header.format === 'binary_little_endian');
  checkCounts(file, header, bytes.length - header.bodyStart);
  // Before the vertex arrays are allocated: one triangle per face row at least (strips unknown).
  const vertices = header.elements.find((e) => e.name === 'vertex')?.count ?? 0;
  const triangles = header.elements.find((e) => e.name === 'face')?.count ?? 0;
  checkBudget(file, meshLoadBytes(vertices, triangles), options.memoryBudget ?? DEFAULT_MEMORY_BUDGET, { vertices, triangles });

  let positions: Float32Array | undefined;
  let normals: Float32Array | undefined;
  const indices: number[] = [];
  const list: number[] = [];

  for (const element of header.elements) {
    const role = roleOf(file, element);
    const props = element.properties;
    const at = (name: string) => props.findIndex((p) => p.name === name);
    // Rows without properties take no bytes; skipping them keeps a huge count from spinning.
    if (props.length === 0) continue;
    let xyz = [-1, -1, -1], nxyz = [-1, -1, -1], listIndex = -1;
    if (role === 'vertex') {
      xyz = ['x', 'y', 'z'].map(at);
      nxyz = ['nx', 'ny', 'nz'].map(at);
      positions = new Float32Array(element.count * 3);
      if (nxyz.every((i) => i >= 0)) normals = new Float32Array(element.count * 3);
    } else if (role === 'face' || role === 'tristrips') {
      listIndex = props.findIndex((p) => (p.name === 'vertex_indices' || p.name === 'vertex_index') && p.countType);
    }
    const listType = listIndex >= 0 ? props[listIndex].type : 'int32';
    const values = new Float64Array(props.length);
    let row = 0;
    try {
      for (; row < element.count; row++) {
        for (let p = 0; p < props.length; p++) {
          const prop = props[p];
          if (!prop.countType) {
            values[p] = source.read(prop.type);
            continue;
          }
          const n = source.read(prop.countType);
          if (!Number.isInteger(n) || n < 0) {
            throw new ModelLoadError(file, `element ${quote(element.name)} row ${row}: list ${quote(prop.name)} has invalid length ${n}`);
          }
          // Bound the loop by the bytes left before running it: a corrupt length of 4e9
          // must fail here, not after billions of reads.
          if (n * Math.min(TYPE_BYTES[prop.type], 2) > source.remaining() + 1) {
            throw new ModelLoadError(file, `element ${quote(element.name)} row ${row}: list ${quote(prop.name)} declares ${n} items, more than the remaining ${source.remaining()} bytes can hold`);
          }
          if (p === listIndex) list.length = 0;
          for (let k = 0; k < n; k++) {
            const x = source.read(prop.type);
            if (p === listIndex) list.push(x);
          }
        }
        if (role === 'vertex' && positions) {
          for (let a = 0; a < 3; a++) positions[row * 3 + a] = values[xyz[a]];
          if (normals) for (let a = 0; a < 3; a++) normals[row * 3 + a] = values[nxyz[a]];
        } else if (role === 'face') {
          // Fan triangulation; faces with fewer than 3 vertices have no area and are skipped.
          for (let k = 1; k + 1 < list.length; k++) indices.push(list[0], list[k], list[k + 1]);
        } else if (role === 'tristrips') {
          appendStrips(list, listType, indices);
        }
      }
    } catch (e) {
      if (e instanceof EndOfData) {
        throw new ModelLoadError(file, `unexpected end of file in element ${quote(element.name)} at row ${row} of ${element.count}`);
      }
      throw e;
    }
  }

  if (!positions) throw new ModelLoadError(file, "PLY has no 'vertex' element");
  if (indices.length === 0) throw new ModelLoadError(file, `PLY has no faces or triangle strips (${positions.length / 3} vertices)`);
  const vertexCount = positions.length / 3;
  for (let i = 0; i < indices.length; i++) {
    const v = indices[i];
    if (!Number.isInteger(v) || v < 0 || v >= vertexCount) {
      throw new ModelLoadError(file, `triangle ${Math.floor(i / 3)} refers to vertex ${v} but only ${vertexCount} exist`);
    }
  }
  const out = Uint32Array.from(indices);
  return normals ? { positions, normals, indices: out } : { positions, indices: out };
}

function roleOf(file: string, element: Element): 'vertex' | 'face' | 'tristrips' | 'other' {
  const names = element.properties.map((p) => p.name);
  if (element.name === 'vertex') {
    for (const axis of ['x', 'y', 'z']) {
      const p = element.properties.find((q) => q.name === axis);
      if (!p) throw new ModelLoadError(file, `element 'vertex' has no ${quote(axis)} property (has: ${quoteList(names)})`);
      if (p.countType) throw new ModelLoadError(file, `vertex property ${quote(axis)} is a list`);
    }
    return 'vertex';
  }
  if (element.name === 'face' || element.name === 'tristrips') {
    const list = element.properties.find((p) => (p.name === 'vertex_indices' || p.name === 'vertex_index') && p.countType);
    if (!list) {
      throw new ModelLoadError(file, `element ${quote(element.name)} has no 'vertex_indices' list (has: ${quoteList(names)})`);
    }
    return element.name;
  }
  return 'other';
}

/**
 * Triangles of the strips in `list`. Triangle i of a strip is (s[i], s[i+1], s[i+2]) with the
 * first two swapped on odd i, so every triangle keeps the strip's winding (the OpenGL
 * GL_TRIANGLE_STRIP rule). -1 ends a strip and resets that parity; writers that declare the
 * list unsigned store -1 as the type's maximum. Repeated indices (strips stitched with
 * degenerate triangles) become zero-area triangles, which prepareModel drops.
 */
function appendStrips(list: number[], type: ScalarType, out: number[]): void {
  const restartAlias = type === 'uint8' ? 0xff : type === 'uint16' ? 0xffff : type === 'uint32' ? 0xffffffff : -1;
  let start = 0;
  for (let k = 0; k <= list.length; k++) {
    if (k < list.length && list[k] !== -1 && list[k] !== restartAlias) continue;
    for (let i = start; i + 2 < k; i++) {
      const odd = (i - start) % 2 === 1;
      out.push(odd ? list[i + 1] : list[i], odd ? list[i] : list[i + 1], list[i + 2]);
    }
    start = k + 1;
  }
}

function readHeader(file: string, bytes: Uint8Array): Header {
  if (!startsWithAscii(bytes, 'ply\n') && !startsWithAscii(bytes, 'ply\r\n')) {
    throw new ModelLoadError(file, "not a PLY file (it does not start with the line 'ply')");
  }
  // Searched with its leading newline so a comment that mentions end_header cannot end the header.
  const found = findAscii(bytes, '\nend_header');
  if (found < 0) throw new ModelLoadError(file, "PLY header has no 'end_header' line");
  const end = found + 1;
  // The body starts after end_header's line terminator (\n; some Windows writers use \r\n).
  let bodyStart = end + 'end_header'.length;
  while (bodyStart < bytes.length && (bytes[bodyStart] === 32 || bytes[bodyStart] === 13)) bodyStart++;
  if (bytes[bodyStart] === 10) bodyStart++;

  const reader = new LineReader(bytes.subarray(0, end));
  let format: Format | undefined;
  const elements: Element[] = [];
  for (;;) {
    const line = reader.read();
    if (line === null) break;
    const t = tokens(line);
    const n = reader.lineNumber;
    const bad = (what: string): never => { throw new ModelLoadError(file, `PLY header line ${n}: ${what}`); };
    if (t.length === 0 || t[0] === 'ply' || t[0] === 'comment' || t[0] === 'obj_info') continue;
    if (t[0] === 'format') {
      if (t[1] !== 'ascii' && t[1] !== 'binary_little_endian' && t[1] !== 'binary_big_endian') {
        bad(`unknown format ${quote(t[1] ?? '')}`);
      }
      format = t[1] as Format;
    } else if (t[0] === 'element') {
      const count = t.length === 3 && /^\d+$/.test(t[2]) ? Number(t[2]) : NaN;
      if (!Number.isSafeInteger(count)) bad(`element line needs a name and a count: ${quote(line)}`);
      elements.push({ name: t[1], count, properties: [] });
    } else if (t[0] === 'property') {
      const element = elements[elements.length - 1];
      if (!element) bad('property before any element');
      if (t[1] === 'list') {
        const countType = typeNamed(t[2]), type = typeNamed(t[3]);
        if (!countType || !type || t.length !== 5) return bad(`bad list property ${quote(line)}`);
        if (countType === 'float32' || countType === 'float64') bad(`list count type ${quote(t[2])} is not an integer type`);
        element.properties.push({ name: t[4], type, countType });
      } else {
        const type = typeNamed(t[1]);
        if (!type || t.length !== 3) return bad(`bad property ${quote(line)}`);
        element.properties.push({ name: t[2], type });
      }
    } else {
      bad(`unknown header keyword ${quote(t[0])}`);
    }
  }
  if (!format) throw new ModelLoadError(file, "PLY header has no 'format' line");
  return { format, elements, bodyStart };
}

/**
 * Rejects counts the body cannot hold before anything is allocated for them: every row needs
 * at least its fixed-size properties and list counts (binary), or one token and a separator
 * per property (ascii).
 */
function checkCounts(file: string, header: Header, bodyBytes: number): void {
  let needed = 0;
  for (const e of header.elements) {
    let row = 0;
    for (const p of e.properties) {
      row += header.format === 'ascii' ? 2 : TYPE_BYTES[p.countType ?? p.type];
    }
    needed += e.count * row;
    const slack = header.format === 'ascii' ? 1 : 0; // the last token needs no separator
    if (needed > bodyBytes + slack) {
      throw new ModelLoadError(file, `element ${quote(e.name)} declares ${e.count} rows, more than the remaining ${bodyBytes} bytes of data can hold`);
    }
  }
}

function findAscii(bytes: Uint8Array, word: string): number {
  const first = word.charCodeAt(0);
  for (let i = bytes.indexOf(first); i >= 0; i = bytes.indexOf(first, i + 1)) {
    if (startsWithAscii(bytes, word, i)) return i;
  }
  return -1;
}

class BinarySource implements ValueSource {
  private readonly view: DataView;
  private offset: number;

  constructor(bytes: Uint8Array, start: number, private readonly little: boolean) {
    this.view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    this.offset = start;
  }

  remaining(): number {
    return this.view.byteLength - this.offset;
  }

  read(type: ScalarType): number {
    const o = this.offset;
    const size = TYPE_BYTES[type];
    if (o + size > this.view.byteLength) throw new EndOfData();
    this.offset = o + size;
    const v = this.view;
    switch (type) {
      case 'int8': return v.getInt8(o);
      case 'uint8': return v.getUint8(o);
      case 'int16': return v.getInt16(o, this.little);
      case 'uint16': return v.getUint16(o, this.little);
      case 'int32': return v.getInt32(o, this.little);
      case 'uint32': return v.getUint32(o, this.little);
      case 'float32': return v.getFloat32(o, this.little);
      case 'float64': return v.getFloat64(o, this.little);
    }
  }
}

function countLines(bytes: Uint8Array, end: number): number {
  let n = 0;
  for (let i = bytes.indexOf(10); i >= 0 && i < end; i = bytes.indexOf(10, i + 1)) n++;
  return n;
}

/** Values as whitespace-separated tokens; rows may span or share lines. */
class AsciiSource implements ValueSource {
  private readonly reader: LineReader;
  private line: string[] = [];
  private next = 0;
  private readonly total: number;
  /** Characters of the lines before the current one: remaining() is an upper bound. */
  private before = 0;
  private currentLength = 0;

  constructor(private readonly file: string, bytes: Uint8Array, start: number, private readonly headerLines: number) {
    this.reader = new LineReader(bytes, start);
    this.total = bytes.length - start;
  }

  remaining(): number {
    return this.total - this.before;
  }

  read(type: ScalarType): number {
    while (this.next >= this.line.length) {
      const l = this.reader.read();
      if (l === null) throw new EndOfData();
      this.before += this.currentLength;
      this.currentLength = l.length + 1;
      this.line = tokens(l);
      this.next = 0;
    }
    const token = this.line[this.next++];
    const x = parseNumber(token);
    const integer = type !== 'float32' && type !== 'float64';
    // NaN/inf are legal float spellings; a non-finite coordinate is reported by prepareModel.
    const valid = integer ? Number.isInteger(x) : !Number.isNaN(x) || /^[+-]?nan$/i.test(token);
    if (!valid) {
      throw new ModelLoadError(this.file, `line ${this.headerLines + this.reader.lineNumber}: ${quote(token)} is not a valid ${type}`);
    }
    return x;
  }
}
