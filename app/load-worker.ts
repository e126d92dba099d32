// The demo's loading worker: it reads and parses the user's files (and the built-in scenes
// that get preprocessed) off the main thread, and it IS octosort/worker: importing the
// library's worker entry installs its build handler on this same worker, so the page's
// OctosortWorker client (model-loader.ts) asks it for the splitting and the orders exactly as
// a user's app does. A 1M-triangle file takes seconds to tokenise, weld and normalise, and
// splitting takes as long again, while the page must keep rendering.
import '../src/worker/worker';
import type { Scene } from '../src/core/scene';
import { singleModelScene } from '../src/core/scenes/default-scene';
import { loadModelFile } from '../src/io/load';
import { loadScene } from '../src/io/scenes';
import { transferList, type LoadJob, type LoadReply } from './load-protocol';

const post = (reply: LoadReply, transfer: Transferable[] = []) => (self as unknown as Worker).postMessage(reply, transfer);

/** At most this often: one message per 64 KiB chunk would flood the page on a big file. */
const PROGRESS_INTERVAL_MS = 50;

async function readWithProgress(file: File): Promise<Uint8Array> {
  const bytes = new Uint8Array(file.size);
  const reader = file.stream().getReader();
  let loaded = 0;
  let lastPost = 0;
  post({ type: 'progress', stage: 'read', loaded: 0, total: file.size });
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    // A file that grew while being read would overflow: stop at the size it had.
    const n = Math.min(value.byteLength, bytes.byteLength - loaded);
    bytes.set(value.subarray(0, n), loaded);
    loaded += n;
    const now = performance.now();
    if (now - lastPost >= PROGRESS_INTERVAL_MS) {
      lastPost = now;
      post({ type: 'progress', stage: 'read', loaded, total: file.size });
    }
  }
  post({ type: 'progress', stage: 'read', loaded, total: file.size });
  return loaded === bytes.byteLength ? bytes : bytes.subarray(0, loaded);
}

/** The scene as parsed, unsplit and without orders: those are octosort/worker's requests. */
async function parse(job: LoadJob): Promise<Scene> {
  if (job.kind === 'scene') return loadScene(job.name);
  const bytes = await readWithProgress(job.file);
  post({ type: 'progress', stage: 'parse', loaded: 0, total: 1 });
  return singleModelScene(await loadModelFile(job.file.name, bytes, { onNotice: (message) => post({ type: 'notice', message }) }));
}

self.addEventListener('message', async (e: MessageEvent) => {
  const job = e.data as LoadJob | { type?: string };
  if (!job || !('kind' in job)) return; // octosort/worker's own requests
  const what = job.kind === 'file' ? job.file.name : job.name;
  try {
    const scene = await parse(job);
    post({ type: 'parsed', scene }, transferList(scene));
  } catch (error) {
    // ModelLoadError messages already start with the file name.
    const text = error instanceof Error ? error.message : String(error);
    post({ type: 'error', message: text.startsWith(what) ? text : `${what}: ${text}` });
  }
});
