// Lets Node scripts (run with tsx) import library code that uses Vite's `?raw` GLSL imports
// (src/webgl/chunks.ts): a `.glsl` file required from TypeScript becomes its text.
// `npx tsx --require ./scripts/raw-glsl.cjs scripts/measure-huge.ts`.
const { readFileSync } = require('node:fs');
for (const ext of ['.glsl', '.vert', '.frag', '.wgsl']) {
  require.extensions[ext] = (module, filename) => {
    module.exports = { __esModule: true, default: readFileSync(filename, 'utf8') };
  };
}
