// The baked format's piece table (OCTOSORT_fixed_orders `pieces`): a prepare=all bake carries
// what raster-neutral drawing needs, and loading it gives the in-memory split's pieces bit for
// bit (sources, unsplit mesh, fragment tests); a corrupted table is named and costs the
// pieces only (the split mesh is then drawn re-tessellated, the orders stay).
import validator from 'gltf-validator';
import { beforeAll, describe, expect, it } from 'vitest';
import type { Model } from '../../src/core/mesh';
import { prepareForOrdering, type PreparedModel } from '../../src/core/prepared-model';
import { stressModel } from '../../src/core/scenes/stress';
import { prepareMesh } from '../../src/core/split/index';
import { pieceClipPlanes, PIECE_CLIP_FLOATS } from '../../src/core/split/piece-clip';
import { packPieceClipPlanes, unpackPieceClipPlanes } from '../../src/core/split/piece-clip-pack';
import { bakeModelFile } from '../../src/io/baked/write';
import { loadModelFile } from '../../src/io/load';
import { crossingGridsObj, expectSameArray, joinGlb, splitGlb, type GltfJson } from './baked-helpers';

const OBJ = crossingGridsObj();

interface PieceDef { version: number; source: number; sourceIndices: number; edges: number }
const pieceDef = (json: GltfJson) => (json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders as unknown as { pieces?: PieceDef }).pieces;

async function load(glb: Uint8Array): Promise<{ model: PreparedModel; notices: string[] }> {
  const notices: string[] = [];
  const model = await loadModelFile('grids.glb', glb, { onNotice: (m) => notices.push(m) });
  return { model, notices };
}

/** Bytes of an accessor's bufferView in the file: stored (meshopt: compressed) and decoded. */
function viewBytes(json: GltfJson, accessor: number): { stored: number; decoded: number } {
  const view = json.bufferViews[json.accessors[accessor].bufferView!] as { byteLength: number; extensions?: { EXT_meshopt_compression?: { byteLength: number } } };
  return { stored: view.extensions?.EXT_meshopt_compression?.byteLength ?? view.byteLength, decoded: view.byteLength };
}

describe('the piece table of a prepare=all bake', () => {
  let memory: PreparedModel;
  let plain: Uint8Array, packed: Uint8Array;
  beforeAll(async () => {
    memory = prepareForOrdering(await loadModelFile('grids.obj', OBJ), 'all');
    plain = (await bakeModelFile('grids.obj', OBJ, { prepare: 'all' })).glb;
    packed = (await bakeModelFile('grids.obj', OBJ, { prepare: 'all', compress: 'meshopt' })).glb;
  });

  it('loads as the in-memory split\'s pieces, bit for bit (plain and meshopt)', async () => {
    const mp = memory.pieces!;
    const planes = mp.planes ?? pieceClipPlanes(mp.original, memory.mesh, mp.source, mp.reference);
    for (const glb of [plain, packed]) {
      const { model, notices } = await load(glb);
      expect(notices).toEqual([]);
      expect(model.fixedOrders).toBeDefined();
      const p = model.pieces!;
      expect(p, 'pieces attached').toBeDefined();
      // The bake leaves out zero-area pieces: the loaded triangles are a subsequence of the in-memory split's.
      const T = model.mesh.indices.length / 3, mi = memory.mesh.indices, li = model.mesh.indices;
      const kept: number[] = [];
      for (let t = 0, j = 0; t < mi.length / 3 && j < T; t++) {
        const same = [0, 1, 2].every((k) => mi[t * 3 + k] === li[j * 3 + k]) || glb === packed; // meshopt rotates corners
        if (same && (glb !== packed || samePiece(memory, model, t, j))) { kept.push(t); j++; }
      }
      expect(kept.length).toBe(T);
      expect(T).toBeGreaterThan(mp.original.indices.length / 3);
      expectSameArray(p.source, kept.map((t) => mp.source[t]), 'source');
      expectSameArray(p.original.indices, mp.original.indices, 'unsplit triangles');
      expectSameArray(p.original.positions.subarray(0, mp.original.positions.length), mp.original.positions, 'unsplit positions');
      // The loader normalises the file's normals again (float32 rounding of unit vectors: not bit-exact).
      const n = p.original.normals;
      let worst = 0;
      for (let i = 0; i < mp.original.normals.length; i++) worst = Math.max(worst, Math.abs(n[i] - mp.original.normals[i]));
      expect(worst, 'unsplit normals').toBeLessThan(1e-6);
      const want = new Float32Array(T * PIECE_CLIP_FLOATS);
      kept.forEach((t, i) => want.set(planes.subarray(t * PIECE_CLIP_FLOATS, (t + 1) * PIECE_CLIP_FLOATS), i * PIECE_CLIP_FLOATS));
      expectSameArray(p.planes!, want, 'fragment tests');
    }
  });

  it('costs 36 B of edge tests and 2 B of source id per piece, plus 6 B per source triangle (16-bit ids; measured: plain and meshopt)', () => {
    const bytes = (glb: Uint8Array) => {
      const { json } = splitGlb(glb);
      const d = pieceDef(json)!;
      const ids = viewBytes(json, d.source), edges = viewBytes(json, d.edges);
      expect(json.accessors[d.sourceIndices].bufferView, 'ids share a view').toBe(json.accessors[d.source].bufferView);
      expect(json.accessors[d.edges].bufferView, 'edge tests have their own').not.toBe(json.accessors[d.source].bufferView);
      return { ids, edges, pieces: json.accessors[d.source].count, sources: json.accessors[d.sourceIndices].count / 3, idBytes: json.accessors[d.source].componentType === 5123 ? 2 : 4 };
    };
    const raw = bytes(plain), mo = bytes(packed);
    expect(pieceDef(splitGlb(plain).json)!.version).toBe(1);
    expect(raw.edges.stored).toBe(raw.pieces * 36);
    expect(raw.idBytes).toBe(2);
    expect(raw.ids.stored).toBeGreaterThanOrEqual(raw.pieces * 2 + raw.sources * 6);
    expect(raw.ids.stored).toBeLessThanOrEqual(raw.pieces * 2 + raw.sources * 6 + 8); // alignment padding
    const perPiece = (b: typeof raw) => (b.edges.stored + b.ids.stored) / b.pieces;
    console.log(`piece table, ${raw.pieces} pieces of ${raw.sources} sources: raw ${perPiece(raw).toFixed(2)} B/piece (edges ${raw.edges.stored}, ids ${raw.ids.stored}); meshopt ${perPiece(mo).toFixed(2)} B/piece (edges ${mo.edges.stored}, ids ${mo.ids.stored}, decoded ${mo.ids.decoded} as 32-bit)`);
    expect(perPiece(mo)).toBeLessThan(perPiece(raw));
  });

  it('passes the Khronos validator with no errors, plain and meshopt', async () => {
    for (const glb of [plain, packed]) {
      const issues = await validator.validateBytes(glb, { maxIssues: 50 });
      expect(issues.issues.messages.filter((m: { severity: number }) => m.severity === 0), JSON.stringify(issues.issues.messages.slice(0, 5))).toEqual([]);
    }
  });

  it('a prepare=none bake has no table; a split bake without one (an older file) loads with its orders and no pieces', async () => {
    const none = splitGlb((await bakeModelFile('grids.obj', OBJ)).glb);
    expect(pieceDef(none.json)).toBeUndefined();
    const old = splitGlb(plain);
    delete (old.json.meshes[0].primitives[0].extensions!.OCTOSORT_fixed_orders as { pieces?: unknown }).pieces;
    const { model, notices } = await load(joinGlb(old.json, old.bin));
    expect(notices).toEqual([]);
    expect(model.fixedOrders).toBeDefined();
    expect(model.pieces).toBeUndefined();
  });

  /** A corrupted copy: one notice matching `message`, no pieces, the orders still the file's. */
  async function expectRejected(corrupt: (c: ReturnType<typeof splitGlb>, d: PieceDef) => void, message: RegExp) {
    const copy = splitGlb(plain);
    corrupt(copy, pieceDef(copy.json)!);
    const { model, notices } = await load(joinGlb(copy.json, copy.bin));
    expect(notices.length, notices.join('\n')).toBe(1);
    expect(notices[0]).toMatch(message);
    expect(model.pieces).toBeUndefined();
    expect(model.fixedOrders).toBeDefined();
  }
  const values = (c: ReturnType<typeof splitGlb>, accessor: number) => {
    const a = c.json.accessors[accessor], view = c.json.bufferViews[a.bufferView!];
    const at = c.bin.byteOffset + (view.byteOffset ?? 0) + (a.byteOffset ?? 0);
    return a.componentType === 5126 ? new Float32Array(c.bin.buffer, at, a.count * 3) : a.componentType === 5123 ? new Uint16Array(c.bin.buffer, at, a.count) : new Uint32Array(c.bin.buffer, at, a.count);
  };

  it('a source id out of range is named', async () => {
    await expectRejected((c, d) => { values(c, d.source)[7] = 60000; }, new RegExp(`accessor ${'\\d+'} \\(pieces.source\\)\\[7\\] = 60000 is not a source triangle.*drawn re-tessellated`));
  });
  it('a wrong source id (in range) is named', async () => {
    await expectRejected((c, d) => { const s = values(c, d.source); s[11] = (s[11] + 200) % (c.json.accessors[d.sourceIndices].count / 3); }, /pieces.source\): piece 11 does not lie in its source triangle/);
  });
  it('a source corner that is not a vertex is named', async () => {
    await expectRejected((c, d) => { values(c, d.sourceIndices)[5] = 65535; }, /pieces.sourceIndices\)\[5\] = 65535 is not a vertex/);
  });
  it('a damaged edge test is named', async () => {
    // The first internal edge of a piece (boundary edges are (0, 0, 1)), negated: it then rejects its own piece.
    await expectRejected((c, d) => {
      const e = values(c, d.edges);
      let i = 0;
      while (e[i * 3] === 0 && e[i * 3 + 1] === 0) i++;
      for (let k = 0; k < 3; k++) e[i * 3 + k] = -e[i * 3 + k] * 4;
    }, /pieces.edges\): piece \d+ rejects its own centroid/);
    await expectRejected((c, d) => { values(c, d.edges)[4] = NaN; }, /pieces.edges\) holds NaN at entry 1 \(piece 0\)/);
  });
  it('flat pieces that keep nothing load; a real piece emptied to keep nothing is named', async () => {
    // The split gives a piece that is flat in reference coordinates tests no fragment passes
    // (0, 0, -1) (core/split/piece-clip.ts); the grids have some, and the file above loaded
    // without a notice. Emptying a piece of real area the same way must be caught.
    const e = values(splitGlb(plain), pieceDef(splitGlb(plain).json)!.edges);
    const emptied = (i: number) => [0, 1, 2].every((k) => e[i * 9 + k * 3] === 0 && e[i * 9 + k * 3 + 1] === 0 && e[i * 9 + k * 3 + 2] === -1);
    let flat = 0;
    for (let i = 0; i < e.length / 9; i++) if (emptied(i)) flat++;
    expect(flat, 'the grids bake has flat pieces').toBeGreaterThan(0);
    await expectRejected((c, d) => {
      const x = values(c, d.edges);
      let i = 0;
      while (x[i * 3] === 0 && x[i * 3 + 1] === 0) i++;
      const piece = Math.floor(i / 3);
      for (let k = 0; k < 3; k++) x.set([0, 0, -1], piece * 9 + k * 3);
    }, /pieces.edges\): piece \d+ rejects its own centroid/);
  });
  it('a table of the wrong shape or an unknown version is named by the glTF reader', async () => {
    await expectRejected((c, d) => { c.json.accessors[d.edges].count -= 3; }, /piece table of .* not used: accessors\[\d+\]\.count is \d+; the piece edges .* need 3 per triangle/);
    await expectRejected((c, d) => { c.json.accessors[d.source].type = 'VEC2'; }, /piece table of .* not used: accessors\[\d+\]\.componentType .*source needs SCALAR/);
    await expectRejected((_c, d) => { d.version = 2; }, /piece table of .* not used: version 2 is not 1/);
  });
});

describe('the 9-float packing of the fragment tests', () => {
  it('gives back every test bit for bit on split meshes (ties included)', () => {
    for (const kind of ['crossing-planes', 'thin-shell', 'boxes'] as const) {
      const m = stressModel(kind, 1);
      const r = prepareMesh(m.mesh, { mode: 'all' });
      const planes = pieceClipPlanes(m.mesh, r.mesh, r.source, r.reference);
      const packed = packPieceClipPlanes(planes);
      expect(packed, kind).not.toBeNull();
      expectSameArray(unpackPieceClipPlanes(packed!), planes, kind);
      let ties = 0;
      for (let i = 3; i < planes.length; i += 4) ties += planes[i] === 0 ? 1 : 0;
      expect(ties, `${kind}: exclusive edges exist`).toBeGreaterThan(0);
    }
  });
  it('refuses a tie flag that does not follow from the line', () => {
    const planes = new Float32Array(PIECE_CLIP_FLOATS).fill(0);
    planes.set([0.5, 1, 0, 0], 0); // b > 0 means inclusive; flagged exclusive
    expect(packPieceClipPlanes(planes)).toBeNull();
  });
});

/** Whether in-memory triangle t and loaded triangle j are the same corners up to rotation (meshopt). */
function samePiece(memory: Model, loaded: Model, t: number, j: number): boolean {
  const a = [0, 1, 2].map((k) => memory.mesh.indices[t * 3 + k]), b = [0, 1, 2].map((k) => loaded.mesh.indices[j * 3 + k]);
  return [0, 1, 2].some((r) => a.every((v, k) => v === b[(k + r) % 3]));
}
