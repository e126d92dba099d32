import { fileURLToPath } from 'node:url';
import { dirname, resolve } from 'node:path';
import type { ViteDevServer } from 'vite';

export const PROJECT_ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');

/**
 * Serves the project's pages on a free loopback port with Vite's dev server (the same code
 * path as `npm start`). Returns the base URL.
 */
export async function startServer(): Promise<{ url: string; server: ViteDevServer }> {
  // Loaded here, not at the top: Vite takes about 2 s to import, and the CLI imports this
  // module (PROJECT_ROOT) also on runs that end at an argument error, before any server.
  const { createServer } = await import('vite');
  const server = await createServer({
    root: PROJECT_ROOT,
    configFile: resolve(PROJECT_ROOT, 'vite.config.ts'),
    logLevel: 'error',
    clearScreen: false,
    server: { port: 0, host: '127.0.0.1', strictPort: false, hmr: false, watch: null },
  });
  await server.listen();
  const address = server.httpServer?.address();
  if (!address || typeof address === 'string') throw new Error('dev server has no TCP address');
  return { url: `http://127.0.0.1:${address.port}`, server };
}
