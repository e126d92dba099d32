import { availableParallelism } from 'node:os';
import { defineConfig } from 'vitest/config';

// Two projects chosen by file name, not by a hand-kept list:
//   *.browser.test.ts  drive headless Chromium (SwiftShader) through playwright-core;
//                      they run one file at a time because each starts a browser.
//   *.test.ts          everything else, plain Node.
export default defineConfig({
  test: {
    projects: [
      {
        extends: true,
        test: {
          name: 'node',
          include: ['test/**/*.test.ts'],
          exclude: ['test/**/*.browser.test.ts', 'node_modules/**'],
          environment: 'node',
          testTimeout: 60_000,
          // Vitest's default is one worker fewer than the cores: a single worker on a 2-core CI
          // machine, leaving a core idle through these CPU-bound files. Two at least.
          maxWorkers: Math.max(2, availableParallelism() - 1),
        },
      },
      {
        extends: true,
        test: {
          name: 'browser',
          include: ['test/**/*.browser.test.ts'],
          environment: 'node',
          testTimeout: 180_000,
          hookTimeout: 180_000,
          // Two workers, each running its share of the browser files in turn (isolate: false), so
          // playwright-core and the sources the tests import are loaded once per worker, not once
          // per file. Nothing in those modules holds state between files: each file starts and
          // closes its own Chromium. One worker left a 2-core machine's second core mostly idle
          // (13 min 52 s wall for 8 min 18 s of CPU); two Chromiums share the cores instead.
          fileParallelism: true,
          maxWorkers: 2,
          isolate: false,
          // Its own group, after the node files: a group's projects must share one worker count.
          sequence: { groupOrder: 1 },
          // One dev server for every browser file (test/support/dev-server.global.ts).
          globalSetup: ['test/support/dev-server.global.ts'],
        },
      },
    ],
  },
});
