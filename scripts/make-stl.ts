// Writes a binary STL of a UV sphere with about N triangles (default 5,000,000), for the
// huge-mesh checks: `npx tsx scripts/make-stl.ts OUT.stl [--triangles N]`. Binary STL is 50
// bytes per triangle (a 5M-triangle file is 250 MB), streamed out in 1 MiB chunks so the
// script itself stays small in memory.
import { openSync, writeSync, closeSync } from 'node:fs';

const args = process.argv.slice(2);
const out = args.find((a) => !a.startsWith('--'));
const t = args.indexOf('--triangles');
const target = t >= 0 ? Number(args[t + 1]) : 5_000_000;
if (!out || !Number.isFinite(target) || target < 8) {
  console.error('usage: npx tsx scripts/make-stl.ts OUT.stl [--triangles N]');
  process.exit(2);
}
// 2 * segments * (rings - 1) triangles with segments = 2 * rings.
const rings = Math.max(3, Math.round(Math.sqrt(target / 4)));
const segments = 2 * rings;
const triangles = 2 * segments * (rings - 1);
const fd = openSync(out, 'w');
const header = Buffer.alloc(84);
header.write(`octosort scripts/make-stl.ts: UV sphere ${segments}x${rings}`, 0, 'ascii');
header.writeUInt32LE(triangles, 80);
writeSync(fd, header);
const chunk = Buffer.alloc(50 * 20_000);
let used = 0;
const point = (i: number, j: number): [number, number, number] => {
  const theta = (Math.PI * j) / (rings - 1), phi = (2 * Math.PI * i) / segments;
  return [Math.sin(theta) * Math.cos(phi), Math.cos(theta), Math.sin(theta) * Math.sin(phi)];
};
const facet = (a: number[], b: number[], c: number[]) => {
  const o = used * 50;
  chunk.fill(0, o, o + 12); // normal: readers recompute it
  [a, b, c].forEach((p, k) => p.forEach((v, d) => chunk.writeFloatLE(v, o + 12 + k * 12 + d * 4)));
  chunk.writeUInt16LE(0, o + 48);
  if (++used === 20_000) {
    writeSync(fd, chunk);
    used = 0;
  }
};
for (let j = 0; j < rings - 1; j++) {
  for (let i = 0; i < segments; i++) {
    const a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
    facet(a, c, b);
    facet(a, d, c);
  }
}
writeSync(fd, chunk.subarray(0, used * 50));
closeSync(fd);
console.log(`${out}: ${triangles.toLocaleString('en-US')} triangles, ${(84 + 50 * triangles).toLocaleString('en-US')} bytes`);
