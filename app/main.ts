// The demo page: WebGL2 or a clear message, then the Demo (menu, camera, statistics, file
// loading, compare view) on the full-window canvas. WebGPU is probed first: where it gives
// a device, the menu lists the WebGPU methods too (drawn on a second canvas over the first);
// where it does not, they are listed disabled with the reason.
import { GlContext } from '../src/gl/context';
import '../src/methods/all';
import { WebGpuContext, webGpuUnavailableReason } from '../src/webgpu/device';
import { Demo, type DemoWebGpu } from './demo';
import { Notices } from './notices';
import { installTestHook } from './test-hook';
import { WebGpuView } from './webgpu-view';

/** How long the demo waits for an adapter and device before listing WebGPU as unavailable. */
const WEBGPU_PROBE_MS = 5000;

async function probeWebGpu(): Promise<DemoWebGpu> {
  const reason = webGpuUnavailableReason();
  if (reason) return { view: null, reason };
  let timer = 0;
  try {
    const timeout = new Promise<never>((_, reject) => {
      timer = window.setTimeout(() => reject(new Error(`WebGPU gave no device within ${WEBGPU_PROBE_MS / 1000} s`)), WEBGPU_PROBE_MS);
    });
    const ctx = await Promise.race([WebGpuContext.create(), timeout]);
    return { view: new WebGpuView(ctx, document.getElementById('view-webgpu') as HTMLCanvasElement), reason: null };
  } catch (e) {
    return { view: null, reason: (e as Error).message };
  } finally {
    clearTimeout(timer);
  }
}

const canvas = document.getElementById('view') as HTMLCanvasElement;
const notices = new Notices(document.getElementById('message') as HTMLElement);

function fail(text: string): void {
  notices.showMessage(text);
  // Tests and scripts waiting for 'ready' stop waiting at once.
  document.title = 'octosort: failed';
}

async function start(): Promise<void> {
  let ctx: GlContext;
  try {
    ctx = new GlContext(canvas);
  } catch (e) {
    fail(`octosort needs WebGL2, which this browser does not provide.\n${(e as Error).message}`);
    return;
  }
  const webgpu = await probeWebGpu();
  const demo = new Demo(ctx, canvas, notices, document.getElementById('menu') as HTMLElement, webgpu);
  installTestHook(demo, notices);
  await demo.start();
}

start().catch((e) => fail(`octosort failed to start: ${(e as Error).message}`));
