import { mkdirSync, writeFileSync } from 'node:fs';
import { STRESS_KINDS, stressModel } from '../../../src/core/scenes/stress';
import { generateBuiltin } from '../../../src/core/scenes/builtins';
const write = (name: string, m: { positions: Float32Array; indices: Uint32Array }) => {
  const lines: string[] = [];
  for (let v = 0; v < m.positions.length; v += 3) lines.push(`v ${m.positions[v]} ${m.positions[v + 1]} ${m.positions[v + 2]}`);
  for (let t = 0; t < m.indices.length; t += 3) lines.push(`f ${m.indices[t] + 1} ${m.indices[t + 1] + 1} ${m.indices[t + 2] + 1}`);
  mkdirSync('/tmp/octosort-issue-17-models', { recursive: true });
  writeFileSync(`/tmp/octosort-issue-17-models/${name}.obj`, lines.join('\n') + '\n');
};
for (const k of STRESS_KINDS) write(`stress-${k}`, stressModel(k, 1).mesh);
for (const b of ['sphere', 'teapot', 'bunny', 'sponge-flat']) write(b, generateBuiltin(b).mesh);
