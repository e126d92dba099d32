import { parseSplitMode, type SplitMode } from '../core/prepared-model';
import type { MethodOptions } from './types';

/**
 * A method as front ends name it: `ID` or `ID:KEY=VALUE/KEY=VALUE` (e.g. `dualpeel:passes=5`).
 * The whole text is the label in result files, so two variants of a method stay apart.
 */
export interface MethodSpec {
  label: string;
  id: string;
  options: MethodOptions;
  /**
   * `prepare=MODE` is not a method option but a scene one (the mesh is split before upload,
   * for any method): it is taken out of `options` so that `sort:prepare=all` and `sort` can
   * be compared side by side.
   */
  prepare?: SplitMode;
  /**
   * `riskOutsideOrders=true|false`, likewise a scene option (PrepareMeshOptions.riskOutsideOrders:
   * the split also counts the 18 outside orders), so `octosort:prepare=all/riskOutsideOrders=true`
   * and `octosort:prepare=all` can be compared side by side. Absent: the split's default.
   */
  riskOutsideOrders?: boolean;
}

export function parseMethodSpec(text: string): MethodSpec {
  const [id, rest] = text.split(':', 2);
  if (!id) throw new Error(`method '${text}' has no id`);
  const options: MethodOptions = {};
  for (const kv of rest ? rest.split('/') : []) {
    const i = kv.indexOf('=');
    if (i <= 0) throw new Error(`method '${text}': option '${kv}' is not KEY=VALUE`);
    options[kv.slice(0, i)] = parseOptionValue(kv.slice(i + 1));
  }
  const spec: MethodSpec = { label: text, id, options };
  if (options.riskOutsideOrders !== undefined) {
    const v = options.riskOutsideOrders;
    if (typeof v !== 'boolean') throw new Error(`method '${text}': riskOutsideOrders=${v} is not true or false`);
    spec.riskOutsideOrders = v;
    delete options.riskOutsideOrders;
  }
  if (options.prepare === undefined) return spec;
  spec.prepare = parseSplitMode(String(options.prepare));
  delete options.prepare;
  return spec;
}

export function parseOptionValue(v: string): string | number | boolean {
  if (v === 'true') return true;
  if (v === 'false') return false;
  return v !== '' && Number.isFinite(Number(v)) ? Number(v) : v;
}
