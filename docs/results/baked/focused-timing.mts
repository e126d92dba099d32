// Focused timing: plain GLB -> load -> build 8 orders, against baked GLB -> load, alternated, 3 pairs.
// Run: npx tsx docs/results/baked/focused-timing.mts [BUILTIN]   (default sponge@1m)
import { WebIO, Document } from '@gltf-transform/core';
import { loadBuiltinModel } from '../../../src/io/scenes.ts';
import { documentFromGeometry, writeBakedGlb } from '../../../src/io/baked/write.ts';
import { loadModelFile } from '../../../src/io/load.ts';
import { buildFixedOrders } from '../../../src/core/orders.ts';
const m = await loadBuiltinModel(process.argv[2] ?? 'sponge@1m');
const raw = { positions: m.mesh.positions, indices: m.mesh.indices, normals: m.mesh.normals };
const baked = await writeBakedGlb(documentFromGeometry('x.glb', raw, { outside: false }).document, 'none');
const doc = new Document(); const buf = doc.createBuffer();
doc.createScene().addChild(doc.createNode().setMesh(doc.createMesh().addPrimitive(doc.createPrimitive()
  .setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(m.mesh.positions as Float32Array<ArrayBuffer>).setBuffer(buf))
  .setAttribute('NORMAL', doc.createAccessor().setType('VEC3').setArray(m.mesh.normals as Float32Array<ArrayBuffer>).setBuffer(buf))
  .setIndices(doc.createAccessor().setType('SCALAR').setArray(m.mesh.indices as Uint32Array<ArrayBuffer>).setBuffer(buf)))));
const plain = await new WebIO().writeBinary(doc);
const u: number[] = [], b: number[] = [];
for (let i = 0; i < 3; i++) {
  let t = performance.now();
  const x = await loadModelFile('p.glb', plain); buildFixedOrders(x.mesh);
  u.push(performance.now() - t);
  t = performance.now();
  const y = await loadModelFile('b.glb', baked, { onNotice: (s) => { throw new Error(s); } });
  if (!y.fixedOrders) throw new Error('no orders');
  b.push(performance.now() - t);
  console.log(`run ${i}: unbaked ${u[i].toFixed(0)} ms, baked ${b[i].toFixed(0)} ms`);
}
const med = (a: number[]) => [...a].sort((p, q) => p - q)[1];
console.log(`median unbaked ${med(u).toFixed(0)} baked ${med(b).toFixed(0)} ratio ${(med(b) / med(u)).toFixed(2)}`);
