// Time from file bytes to the first correct frame in headless Chromium, baked against unbaked
// in the same run: `npx tsx scripts/measure-first-frame.ts [--cases sponge,sponge-all,bunny,bunny-all,default] [--runs 3] [--size 512] [--out FILE.json]`.
//
// Cases (each bakes its input here, in Node, before the browser starts):
// - sponge / sponge-all: the built-in sponge@1m (1.08M triangles), as a plain GLB (the mesh
//   only) against its bake with prepare=none / prepare=all; octant orders only (the 18
//   outside orders of 1M triangles do not fit octosort's 64 MiB 'auto' budget, so neither
//   path would upload them).
// - bunny / bunny-all: ../shared/models/stanford-bunny.obj (69k) against its bake with
//   prepare=none / prepare=all, outside orders on.
// - default: the default scene's four models, each as a plain GLB against each baked
//   (outside orders on), placed as the default scene places them. One glTF holding the four
//   would not do: octosort's loader merges a glTF scene into one mesh, and the default
//   scene's rotated nodes make it build the orders (docs/OCTOSORT_fixed_orders).
// Each run loads the files through the page (scripts/first-frame-page.ts: octosort/io,
// octosort, octosort/webgl on the page's thread); the unbaked and baked runs alternate, and
// the medians are printed as a Markdown table with the file sizes (raw and meshopt). The
// images of the two paths are compared pixel for pixel (they must be equal).
import { readFileSync, writeFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { parseArgs } from 'node:util';
import { Document, WebIO } from '@gltf-transform/core';
import type { Model } from '../src/core/mesh';
import { bakeModelFile, documentFromGeometry, writeBakedGlb, type BakeOptions } from '../src/io/baked/write';
import { loadBuiltinModel } from '../src/io/scenes';
import { launchChromium } from '../cli/chromium';
import { PROJECT_ROOT, startServer } from '../cli/server';
import type { FirstFrameJob, FirstFrameResult } from './first-frame-page';

const { values } = parseArgs({ options: { cases: { type: 'string' }, runs: { type: 'string' }, size: { type: 'string' }, out: { type: 'string' } } });
const caseNames = (values.cases ?? 'sponge,sponge-all,bunny,bunny-all,default').split(',');
const runs = Number(values.runs ?? 3);
const size = Number(values.size ?? 512);
const BUNNY = resolve(PROJECT_ROOT, '../shared/models/stanford-bunny.obj');

interface FileSet {
  files: Array<{ name: string; bytes: Uint8Array }>;
  /** The same files with EXT_meshopt_compression (for the size column only). */
  meshoptBytes: number;
}
interface Case {
  label: string;
  prepare: 'none' | 'all';
  unbaked: FileSet;
  baked: FileSet;
}

/** The mesh alone, as a GLB: what the asset would be without the extension. */
function plainDocument(model: Model): Document {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const m = model.mesh;
  const small = m.positions.length / 3 <= 65536;
  doc.createScene().addChild(doc.createNode(model.name).setMesh(doc.createMesh(model.name).addPrimitive(doc.createPrimitive()
    .setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(m.positions as Float32Array<ArrayBuffer>).setBuffer(buffer))
    .setAttribute('NORMAL', doc.createAccessor().setType('VEC3').setArray(m.normals as Float32Array<ArrayBuffer>).setBuffer(buffer))
    .setIndices(doc.createAccessor().setType('SCALAR').setArray(small ? Uint16Array.from(m.indices) : (m.indices as Uint32Array<ArrayBuffer>)).setBuffer(buffer)))));
  return doc;
}

async function plainSet(models: Model[]): Promise<FileSet> {
  const files = [], meshopt = [];
  for (const m of models) {
    files.push({ name: `${m.name}.glb`, bytes: await new WebIO().writeBinary(plainDocument(m)) });
    meshopt.push(await writeBakedGlb(plainDocument(m), 'meshopt'));
  }
  return { files, meshoptBytes: meshopt.reduce((s, b) => s + b.length, 0) };
}

/** `tag` keeps the names of different bakes of one model apart (the page fetches by name). */
async function bakedSet(models: Model[], options: BakeOptions, tag: string): Promise<FileSet> {
  const files = [];
  let meshoptBytes = 0;
  for (const m of models) {
    const raw = { positions: m.mesh.positions, indices: m.mesh.indices, normals: m.mesh.normals };
    const { document, report } = documentFromGeometry(`${m.name}.glb`, raw, options);
    process.stderr.write(`  ${m.name}: ${report.trianglesIn} triangles in, ${report.triangles} baked${report.warnings.map((w) => `; warning: ${w}`).join('')}\n`);
    files.push({ name: `${m.name}-${tag}.glb`, bytes: await writeBakedGlb(document, 'none') });
    meshoptBytes += (await writeBakedGlb(documentFromGeometry(`${m.name}.glb`, raw, options).document, 'meshopt')).length;
  }
  return { files, meshoptBytes };
}

async function makeCase(name: string): Promise<Case> {
  const log = (s: string) => process.stderr.write(`${s}\n`);
  log(`baking ${name}`);
  if (name === 'sponge' || name === 'sponge-all') {
    const model = { ...(await loadBuiltinModel('sponge@1m')), name: 'sponge-1m' };
    const prepare = name === 'sponge' ? 'none' : 'all';
    return { label: `sponge@1m, prepare=${prepare}`, prepare, unbaked: await plainSet([model]), baked: await bakedSet([model], { prepare, outside: false }, `baked-${prepare}`) };
  }
  if (name === 'bunny' || name === 'bunny-all') {
    const bytes = new Uint8Array(readFileSync(BUNNY));
    const prepare = name === 'bunny' ? 'none' : 'all';
    const bake = (compress: 'none' | 'meshopt') => bakeModelFile('stanford-bunny.obj', bytes, { prepare, outside: true, compress });
    const baked = await bake('none'), meshopt = await bake('meshopt');
    for (const w of baked.report.warnings) log(`warning: ${w}`);
    log(`  ${baked.report.trianglesIn} triangles in, ${baked.report.triangles} baked`);
    return {
      label: `stanford-bunny (OBJ), prepare=${prepare}`,
      prepare,
      // The OBJ has no meshopt form: its size column repeats the OBJ's.
      unbaked: { files: [{ name: 'stanford-bunny.obj', bytes }], meshoptBytes: bytes.length },
      baked: { files: [{ name: `stanford-bunny-baked-${prepare}.glb`, bytes: baked.glb }], meshoptBytes: meshopt.glb.length },
    };
  }
  if (name === 'default') {
    const models = await Promise.all(['sphere', 'sponge', 'teapot', 'suzanne'].map((n) => loadBuiltinModel(n)));
    return { label: 'default scene (4 files)', prepare: 'none', unbaked: await plainSet(models), baked: await bakedSet(models, { outside: true }, 'baked') };
  }
  throw new Error(`unknown case '${name}' (sponge, sponge-all, bunny, bunny-all, default)`);
}

const cases: Case[] = [];
for (const name of caseNames) cases.push(await makeCase(name));

const { url, server } = await startServer();
const browser = await launchChromium();
const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const kib = (n: number) => `${Math.round(n / 1024).toLocaleString('en-US')}`;
const bytesOf = (s: FileSet) => s.files.reduce((n, f) => n + f.bytes.length, 0);
const rows: string[] = [];
const report: unknown[] = [];
try {
  const page = await browser.browser.newPage();
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  const served = new Map<string, Uint8Array>();
  await page.route('**/__first-frame/**', (route) => {
    const body = served.get(new URL(route.request().url()).pathname.split('/').pop()!);
    return body ? route.fulfill({ body: Buffer.from(body), contentType: 'application/octet-stream' }) : route.fulfill({ status: 404 });
  });
  for (const c of cases) {
    for (const s of [c.unbaked, c.baked]) {
      for (const f of s.files) {
        const other = served.get(f.name);
        if (other && !Buffer.from(other).equals(Buffer.from(f.bytes))) throw new Error(`two different files named ${f.name}`);
        served.set(f.name, f.bytes);
      }
    }
  }
  await page.goto(`${url}/bench.html`);
  await page.waitForFunction(() => /ready|bench/i.test(document.title), null, { timeout: 120_000 });
  const measure = (job: FirstFrameJob) => page.evaluate(async (j) => {
    const m = (await import('/scripts/first-frame-page.ts' as string)) as typeof import('./first-frame-page');
    return m.measureFirstFrame(j);
  }, job);
  // One warm-up so Vite's module graph and the shader compiler are not charged to the first case.
  await measure({ files: [{ name: cases[0].baked.files[0].name, url: `/__first-frame/${cases[0].baked.files[0].name}` }], prepare: 'none', baked: true, size });

  for (const c of cases) {
    const job = (s: FileSet, baked: boolean): FirstFrameJob => ({ files: s.files.map((f) => ({ name: f.name, url: `/__first-frame/${f.name}` })), prepare: c.prepare, baked, size });
    const results: Record<'unbaked' | 'baked', FirstFrameResult[]> = { unbaked: [], baked: [] };
    for (let r = 0; r < runs; r++) {
      for (const which of r % 2 ? (['baked', 'unbaked'] as const) : (['unbaked', 'baked'] as const)) {
        process.stderr.write(`${c.label}: ${which} run ${r + 1}/${runs}\n`);
        results[which].push(await measure(job(which === 'baked' ? c.baked : c.unbaked, which === 'baked')));
      }
    }
    const a = Buffer.from(results.unbaked[0].pixels, 'base64'), b = Buffer.from(results.baked[0].pixels, 'base64');
    let differ = 0, covered = 0;
    for (let i = 0; i < a.length; i += 4) {
      if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) differ++;
      if (a[i] || a[i + 1] || a[i + 2]) covered++;
    }
    const med = (which: 'unbaked' | 'baked', k: keyof FirstFrameResult['ms']) => median(results[which].map((x) => x.ms[k]));
    const cell = (which: 'unbaked' | 'baked') => (['parse', 'split', 'orders', 'upload', 'frame', 'total'] as const).map((k) => med(which, k).toFixed(0)).join(' | ');
    const ordersOf = (which: 'unbaked' | 'baked') => [...new Set(results[which].flatMap((x) => x.orders))].join('+');
    const notices = [...new Set(results.baked.flatMap((x) => x.notices))];
    rows.push(`| ${c.label} | unbaked (${c.unbaked.files.length > 1 ? 'plain GLBs' : c.unbaked.files[0].name.endsWith('.obj') ? 'OBJ' : 'plain GLB'}) | ${results.unbaked[0].triangles.toLocaleString('en-US')} | ${kib(bytesOf(c.unbaked))} / ${kib(c.unbaked.meshoptBytes)} | ${cell('unbaked')} | ${ordersOf('unbaked')} | |`);
    rows.push(`| | baked | ${results.baked[0].triangles.toLocaleString('en-US')} | ${kib(bytesOf(c.baked))} / ${kib(c.baked.meshoptBytes)} | ${cell('baked')} | ${ordersOf('baked')} | ${(med('baked', 'total') / med('unbaked', 'total')).toFixed(2)}; ${differ} of ${covered} covered pixels differ |`);
    if (notices.length) rows.push(`| | notices: ${notices.join('; ')} | | | | | | | | | | |`);
    report.push({ case: c.label, differ, covered, results: Object.fromEntries(Object.entries(results).map(([k, v]) => [k, v.map(({ pixels: _p, ...rest }) => rest)])) });
  }
  if (errors.length) throw new Error(`page errors: ${errors.join('; ')}`);
  const renderer = await page.evaluate(() => {
    const gl = document.createElement('canvas').getContext('webgl2')!;
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    return ext ? String(gl.getParameter(ext.UNMASKED_RENDERER_WEBGL)) : String(gl.getParameter(gl.RENDERER));
  });
  console.log(`Headless Chromium, ${renderer}, ${size}x${size}, median of ${runs} runs (unbaked and baked alternated), ms:\n`);
  console.log('| mesh | file | triangles | KiB raw / meshopt | parse | split | orders | upload | first frame | total | orders from | baked/unbaked total; image |');
  console.log('|---|---|---|---|---|---|---|---|---|---|---|---|');
  console.log(rows.join('\n'));
  if (values.out) writeFileSync(values.out, JSON.stringify({ renderer, size, runs, date: new Date().toISOString(), report }, null, 2) + '\n');
} finally {
  await browser.close();
  await server.close();
}
