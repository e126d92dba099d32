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
          fileParallelism: false,
          // One dev server for every browser file (test/support/dev-server.global.ts).
          globalSetup: ['test/support/dev-server.global.ts'],
        },
      },
    ],
  },
});
