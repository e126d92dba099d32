// Where octosort/three's cost inside a mesh's box goes (issue 12), on this device:
//   npx tsx bench/three-inside-frames.ts [FRAMES] [ROUNDS]
// The teapot from inside its box and from outside, at 512x512 and at 24x24 (almost no pixels:
// what is left is the vertex side and the draw path), drawn by three in file order (DoubleSide,
// one pass) and through octosort: clip distances + ray test (the default), fragment discard
// without the ray test, and a draw per pass (multiDraw off). Median ms per frame, each frame
// waited for with a 1-pixel read (three.html's timeFrames), the median over ROUNDS
// interleaved rounds (every variant once per round, so a shared machine's drift spreads over
// all of them). A measurement, not a test.
import type { ThreePageApi, ThreeRenderRequest } from '../app/three-api';
import { HeadlessSession } from '../cli/headless';

const frames = Number(process.argv[2] ?? 9);
const rounds = Number(process.argv[3] ?? 3);
const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[xs.length >> 1];
const s = await HeadlessSession.start();
try {
  await s.openRenderPage();
  const page = await s.openExtraPage('/three.html');
  const d = await s.describeScene({ scene: 'teapot' });
  const m = d.objects[0].modelMatrix;
  const inside = { kind: 'look' as const, eye: [m[12] + 0.1 * m[0], m[13] + 0.05 * m[5], m[14] + 0.1 * m[10]] as [number, number, number], target: [m[12] + m[0], m[13] + 0.2 * m[5], m[14] + 0.3 * m[10]] as [number, number, number] };
  const outside = { kind: 'test' as const, frame: 90 };
  const time = (r: ThreeRenderRequest) => page.evaluate(([q, n]) => (window as unknown as { octosortThree: ThreePageApi }).octosortThree.timeFrames(q, n, 2), [r, frames] as const);
  const variants: Array<[string, Partial<ThreeRenderRequest>]> = [
    ['three file order', { mode: 'plain' }],
    ['octosort', { mode: 'octosort' }],
    ['octosort discard, no ray test', { mode: 'octosort', clip: 'discard', rayTest: false }],
    ['octosort, a draw per pass', { mode: 'octosort', multiDraw: 'off' }],
  ];
  for (const size of [512, 24]) {
    for (const [where, view] of [['inside', inside], ['outside', outside]] as const) {
      const ms: number[][] = variants.map(() => []);
      const info: string[] = [];
      for (let round = 0; round < rounds; round++) {
        for (let i = 0; i < variants.length; i++) {
          const r = await time({ scene: 'teapot', view, material: 'position', width: size, height: size, alpha: 0.5, mode: 'plain', ...variants[i][1] });
          ms[i].push(r.medianMs);
          info[i] = `calls ${r.calls}, triangles ${r.triangles}`;
        }
      }
      const base = median(ms[0]);
      const row = variants.map(([label], i) => `${label} ${median(ms[i]).toFixed(1)} ms = ${(median(ms[i]) / base).toFixed(2)}x (${info[i]})`);
      console.log(`${size}x${size} ${where}: ${row.join(' | ')}`);
    }
  }
} finally {
  await s.close();
}
