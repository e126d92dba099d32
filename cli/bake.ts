import { readFileSync, writeFileSync, mkdirSync, existsSync } from 'node:fs';
import { dirname, basename, extname } from 'node:path';
import { parseArgs } from 'node:util';
import { SPLIT_MODES } from '../src/core/prepared-model';
import { bakeModelFile, type Compression } from '../src/io/baked/write';
import { isModelFileName, MODEL_FILE_EXTENSIONS } from '../src/io/load';
import { oneOf, UsageError } from './args';

export const BAKE_USAGE = `octosort bake IN OUT.glb [--prepare none|long|intersections|all] [--outside on|off] [--orders key|repaired] [--compress none|meshopt]
  Writes a GLB whose triangle primitives carry their 8 fixed orders (and, with --outside on, the
  default, the 18 outside orders) as OCTOSORT_fixed_orders (docs/OCTOSORT_fixed_orders/), so
  loading it needs no preprocessing and no order building. --orders repaired stores order
  repair's orders (what octosort:orders=repaired draws; slow to bake, 0.4-10 ms per triangle).
  IN: ${MODEL_FILE_EXTENSIONS.join(', ')}.`;

export async function bakeCommand(argv: string[]): Promise<number> {
  let parsed;
  try {
    parsed = parseArgs({
      args: argv,
      allowPositionals: true,
      strict: true,
      options: { prepare: { type: 'string' }, outside: { type: 'string' }, orders: { type: 'string' }, compress: { type: 'string' } },
    });
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
  const [input, output, ...extra] = parsed.positionals;
  if (!input || !output || extra.length) throw new UsageError(`bake needs IN and OUT.glb\n${BAKE_USAGE}`);
  if (!isModelFileName(input)) throw new UsageError(`${input}: not a model file (${MODEL_FILE_EXTENSIONS.join(', ')})`);
  if (extname(output).toLowerCase() !== '.glb') throw new UsageError(`${output}: the output must end in .glb`);
  if (!existsSync(input)) throw new UsageError(`${input}: no such file`);
  const f = parsed.values;
  const prepare = oneOf('prepare', f.prepare ?? 'none', SPLIT_MODES);
  const outside = oneOf('outside', f.outside ?? 'on', ['on', 'off'] as const) === 'on';
  const compress = oneOf<Compression>('compress', f.compress ?? 'none', ['none', 'meshopt']);
  const orders = oneOf('orders', f.orders ?? 'key', ['key', 'repaired'] as const);

  const bytes = readFileSync(input);
  const t0 = performance.now();
  // The input's base name, so messages and the mesh name read 'bunny.obj', not a full path.
  const { glb, report } = await bakeModelFile(basename(input), new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength), { prepare, outside, compress, orders });
  mkdirSync(dirname(output), { recursive: true });
  writeFileSync(output, glb);
  for (const w of report.warnings) console.warn(`warning: ${w}`);
  const ms = (performance.now() - t0).toFixed(0);
  console.log(`wrote ${output}: ${glb.length} bytes (input ${bytes.length}), ${report.primitives} primitive(s), ${report.triangles} triangles (${report.trianglesIn} in), prepare=${prepare} outside=${outside ? 'on' : 'off'} orders=${orders}${report.mirrored < report.primitives ? ` (${report.primitives - report.mirrored} primitive(s) stored unmirrored)` : ''} compress=${compress}, ${ms} ms`);
  return 0;
}
