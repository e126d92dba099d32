// Lets Node scripts (run with tsx) import library code that uses Vite's `?raw` imports (the
// GLSL chunks of src/webgl/chunks.ts): such a module becomes its file's text.
//   npx tsx --import ./scripts/raw-import.mjs scripts/measure-huge.mts
import { register } from 'node:module';
register('data:text/javascript,' + encodeURIComponent(`
import { readFileSync } from 'node:fs';
export async function resolve(specifier, context, next) {
  if (!specifier.endsWith('?raw')) return next(specifier, context);
  return { url: new URL(specifier, context.parentURL).href, shortCircuit: true };
}
export async function load(url, context, next) {
  if (!url.endsWith('?raw')) return next(url, context);
  const text = readFileSync(new URL(url.slice(0, -4)), 'utf8');
  return { format: 'module', source: 'export default ' + JSON.stringify(text) + ';', shortCircuit: true };
}`));
