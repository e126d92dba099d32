// Global setup of the browser project: one Vite dev server for the whole run. Every
// HeadlessSession (cli/headless.ts) in the test workers finds its URL in the environment and
// uses it instead of starting its own; the transforms of the pages' modules are then done once
// per run, not once per file, and no two servers ever run Vite's dependency optimiser at once.
// The server has no file watcher (cli/server.ts), which is safe because no browser test writes
// a file the pages load (they write to the OS temporary directory).
import { DEV_SERVER_URL_ENV } from '../../cli/headless';
import { startServer } from '../../cli/server';

export default async function setup(): Promise<() => Promise<void>> {
  const { url, server } = await startServer();
  // Read by the worker processes, which inherit this process's environment.
  process.env[DEV_SERVER_URL_ENV] = url;
  return async () => {
    delete process.env[DEV_SERVER_URL_ENV];
    await server.close();
  };
}
