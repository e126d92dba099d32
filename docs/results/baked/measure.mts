// File sizes and Node load times of the baked format (docs/OCTOSORT_fixed_orders/README.md).
// Run: npx tsx docs/results/baked/measure.mts [--models sphere,sponge,teapot,suzanne,bunny-file,sponge@1m] [--runs 3]
// For each model: the plain GLB (mesh only), the baked GLB (octant orders only, and with the
// 18 outside orders), raw and meshopt, gzip -9 of each; what the orders cost under other
// encodings; and the time from file bytes to a Model with its orders, baked against unbaked.
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { parseArgs } from 'node:util';
import { MeshoptEncoder } from 'meshoptimizer';
import type { Model } from '../../../src/core/mesh';
import { buildFixedOrders, buildOutsideOrders, buildOutsideTriangleOrders } from '../../../src/core/orders';
import { prepareForOrdering, type SplitMode } from '../../../src/core/prepared-model';
import { documentFromGeometry, writeBakedGlb } from '../../../src/io/baked/write';
import { loadModelFile } from '../../../src/io/load';
import { loadBuiltinModel } from '../../../src/io/scenes';
import { Document, WebIO } from '@gltf-transform/core';

const { values } = parseArgs({ options: { models: { type: 'string' }, runs: { type: 'string' }, prepare: { type: 'string' } } });
const names = (values.models ?? 'sphere,sponge,teapot,suzanne,bunny-file,sponge@1m').split(',');
const runs = Number(values.runs ?? 3);
const prepare = (values.prepare ?? 'none') as SplitMode;
const BUNNY = '/work/shared/models/stanford-bunny.obj';
await MeshoptEncoder.ready;

const kb = (n: number) => `${(n / 1024).toFixed(0)} KiB`;
const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
async function time(f: () => Promise<unknown>): Promise<number> {
  const ms: number[] = [];
  for (let i = 0; i < runs; i++) { const t = performance.now(); await f(); ms.push(performance.now() - t); }
  return median(ms);
}

/** The mesh alone: what the asset would be without the extension. */
function plainDocument(model: Model): Document {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const m = model.mesh;
  doc.createScene().addChild(doc.createNode().setMesh(doc.createMesh().addPrimitive(doc.createPrimitive()
    .setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(m.positions as Float32Array<ArrayBuffer>).setBuffer(buffer))
    .setAttribute('NORMAL', doc.createAccessor().setType('VEC3').setArray(m.normals as Float32Array<ArrayBuffer>).setBuffer(buffer))
    .setIndices(doc.createAccessor().setType('SCALAR').setArray(m.positions.length / 3 <= 65536 ? Uint16Array.from(m.indices) : m.indices as Uint32Array<ArrayBuffer>).setBuffer(buffer)))));
  return doc;
}

/** Bytes per triangle per order of the orders under each encoding (all 26 orders). */
function encodings(model: Model): Record<string, number> {
  const f = buildFixedOrders(model.mesh);
  const T = f.triangleCount;
  const all = new Uint32Array(26 * T);
  f.triangleOrder.forEach((o, i) => all.set(o, i * T));
  all.set(buildOutsideTriangleOrders(model.mesh), 8 * T);
  const out: Record<string, number> = {};
  const add = (k: string, n: number) => { out[k] = (out[k] ?? 0) + n / (26 * T); };
  const outside = buildOutsideOrders(model.mesh).indices;
  for (let i = 0; i < 26; i++) {
    const perm = all.subarray(i * T, (i + 1) * T).slice();
    const bytes = new Uint8Array(perm.buffer);
    add('permutation, raw (u16 when T <= 65536)', T <= 65536 ? 2 * T : 4 * T);
    add('permutation u32, meshopt ATTRIBUTES (written)', MeshoptEncoder.encodeGltfBuffer(bytes, T, 4, 'ATTRIBUTES').length);
    add('permutation u32, meshopt INDICES (index sequence)', MeshoptEncoder.encodeGltfBuffer(bytes, T, 4, 'INDICES').length);
    const d = new Uint32Array(T);
    for (let r = 0; r < T; r++) { const x = perm[r] - (r ? perm[r - 1] : 0); d[r] = ((x << 1) ^ (x >> 31)) >>> 0; }
    add('delta (zigzag) u32, meshopt ATTRIBUTES', MeshoptEncoder.encodeGltfBuffer(new Uint8Array(d.buffer), T, 4, 'ATTRIBUTES').length);
    add('permutation u32, gzip -9', gzipSync(bytes, { level: 9 }).length);
    const ib = i < 8 ? f.indices.subarray(i * 3 * T, (i + 1) * 3 * T) : outside.subarray((i - 8) * 3 * T, (i - 7) * 3 * T);
    const ibytes = new Uint8Array(Uint32Array.from(ib).buffer);
    add('index buffer, raw', (model.mesh.positions.length / 3 <= 65536 ? 2 : 4) * 3 * T);
    add('index buffer, meshopt TRIANGLES', MeshoptEncoder.encodeGltfBuffer(ibytes, 3 * T, 4, 'TRIANGLES').length);
    add('index buffer, meshopt INDICES', MeshoptEncoder.encodeGltfBuffer(ibytes, 3 * T, 4, 'INDICES').length);
  }
  return out;
}

for (const name of names) {
  const fromFile = name === 'bunny-file';
  const fileBytes = fromFile ? new Uint8Array(readFileSync(BUNNY)) : null;
  const loaded = fromFile ? await loadModelFile('stanford-bunny.obj', fileBytes!) : await loadBuiltinModel(name);
  const model = prepareForOrdering(loaded, prepare);
  const T = model.mesh.indices.length / 3;
  const plain = await new WebIO().writeBinary(plainDocument(model));
  const plainMo = await writeBakedGlb(plainDocument(model), 'meshopt');
  const raw = { positions: model.mesh.positions, indices: model.mesh.indices, normals: model.mesh.normals };
  // The model is already split: bake it with prepare none (the orders are the same either way).
  const bake = async (outside: boolean, compress: 'none' | 'meshopt') => writeBakedGlb(documentFromGeometry(`${name}.glb`, raw, { outside }).document, compress);
  const octRaw = await bake(false, 'none'), allRaw = await bake(true, 'none');
  const octMo = await bake(false, 'meshopt'), allMo = await bake(true, 'meshopt');
  console.log(`\n## ${name}: ${T} triangles, ${model.mesh.positions.length / 3} vertices (prepare=${prepare})`);
  if (fileBytes) console.log(`input OBJ ${kb(fileBytes.length)}`);
  const row = (label: string, b: Uint8Array) => console.log(`${label.padEnd(34)} ${kb(b.length).padStart(10)}  gzip ${kb(gzipSync(b, { level: 9 }).length).padStart(9)}  ${(b.length / T).toFixed(1)} B/tri`);
  row('plain GLB (mesh only)', plain);
  row('plain GLB, meshopt', plainMo);
  row('baked, 8 orders (4 stored)', octRaw);
  row('baked, 8 + 18 (4 + 9 stored)', allRaw);
  row('baked, 8 (4 stored), meshopt', octMo);
  row('baked, 8 + 18 (4 + 9), meshopt', allMo);
  if (T <= 400_000) {
    console.log('orders, bytes per triangle per order:');
    for (const [k, v] of Object.entries(encodings(model))) console.log(`  ${k.padEnd(50)} ${v.toFixed(2)}`);
  }
  // Time from bytes to a Model with its 8 orders (+ outside orders), baked vs unbaked, same run.
  const unbakedBytes = fileBytes ?? plain;
  const unbakedName = fromFile ? 'stanford-bunny.obj' : `${name}.glb`;
  const quiet = { onNotice: (m: string) => { throw new Error(m); } };
  for (const [label, baked, outside] of [['8 orders', octRaw, false], ['8 + 18 orders', allRaw, true], ['8 + 18 orders, meshopt', allMo, true]] as const) {
    const unbakedMs = await time(async () => {
      const m = prepareForOrdering(await loadModelFile(unbakedName, unbakedBytes), prepare);
      buildFixedOrders(m.mesh);
      if (outside) buildOutsideOrders(m.mesh);
    });
    const bakedMs = await time(async () => {
      const m = await loadModelFile(`${name}.glb`, baked, quiet);
      if (!m.fixedOrders || (outside && !m.outsideOrders)) throw new Error('orders not attached');
    });
    console.log(`time to Model + ${label}: unbaked ${unbakedMs.toFixed(0)} ms (from ${fromFile ? 'OBJ' : 'plain GLB'}${prepare !== 'none' ? ` + prepare=${prepare}` : ''}), baked ${bakedMs.toFixed(0)} ms, ratio ${(bakedMs / unbakedMs).toFixed(2)} (median of ${runs}, Node)`);
  }
}
