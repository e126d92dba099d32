// The page's side of the upload in Chromium (SwiftShader here): how long `new OctosortDrawer`
// blocks the main thread for a mesh's orders in rank-table form (the index data gathered in
// chunks while uploading) and in expanded form (one bufferSubData of arrays built beforehand),
// and the JS heap (CDP Runtime.getHeapUsage; typed-array contents are outside it) around it.
//   npx tsx scripts/measure-upload-chromium.mts [sphere@1m ...]
import { HeadlessSession } from '../cli/headless';

const sources = process.argv.slice(2);
const s = await HeadlessSession.start();
try {
  await s.openRenderPage();
  const cdp = await s.page.context().newCDPSession(s.page);
  for (const source of sources.length ? sources : ['sphere@1m']) {
    for (const indexData of ['expanded', 'ranks']) {
      await s.page.evaluate(`(async () => {
        const core = await import('/src/index.ts');
        const { generateBuiltin } = await import('/src/core/scenes/builtins.ts');
        const model = generateBuiltin(${JSON.stringify(source)});
        window.__m = core.buildMeshOrders(model.mesh, { outside: 'auto', indexData: ${JSON.stringify(indexData)} });
      })()`);
      await cdp.send('HeapProfiler.collectGarbage');
      const before = (await cdp.send('Runtime.getHeapUsage')) as { usedSize: number };
      const r = (await s.page.evaluate(`(async () => {
        const webgl = await import('/src/webgl/index.ts');
        const gl = document.createElement('canvas').getContext('webgl2');
        const t0 = performance.now();
        const drawer = new webgl.OctosortDrawer(gl, window.__m);
        gl.finish();
        const ms = performance.now() - t0;
        const out = { ms, gpu: drawer.byteLength, cpu: drawer.cpuByteLength, error: gl.getError() };
        drawer.dispose();
        window.__m = null;
        return out;
      })()`)) as { ms: number; gpu: number; cpu: number; error: number };
      const after = (await cdp.send('Runtime.getHeapUsage')) as { usedSize: number };
      console.log(`| ${source} | ${indexData} | ${(r.ms / 1000).toFixed(2)} s | ${Math.round(r.gpu / 1e6)} MB | ${Math.round(r.cpu / 1e6)} MB | JS heap ${Math.round(before.usedSize / 1e6)} -> ${Math.round(after.usedSize / 1e6)} MB | GL error ${r.error} |`);
    }
  }
  if (s.errors.length) console.log('page errors:', s.errors);
} finally {
  await s.close();
}
