// The method ids each backend's page registers, known here so that the CLI can reject an
// unknown --method in Node, before it starts a dev server and Chromium (seconds) only to
// find the typo. The page's registry stays the authority: the commands still check the ids
// the page reports, and test/cli/args-in-node.test.ts fails if these lists drift from
// src/methods/all.ts and src/webgpu/registry.ts. (The method modules import GLSL/WGSL with
// Vite's `?raw`, which the CLI's tsx cannot load, so the registry itself is not imported.)
import { UsageError } from './args';

/** src/methods/all.ts's registration order (the page's `api.methods()`). */
export const WEBGL_METHOD_IDS: readonly string[] = ['none', 'sort', 'mcfo', 'octosort', 'wboit', 'peel', 'dualpeel'];

/** src/webgpu/registry.ts's WEBGPU_METHODS order (the WebGPU page's `status().methods`). */
export const WEBGPU_METHOD_IDS: readonly string[] = ['none', 'octosort', 'gpusort', 'abuffer'];

/** Throws the same UsageError the in-page check would, for an id the backend does not have. */
export function checkMethodId(id: string, backend: 'webgl' | 'webgpu'): void {
  if (backend === 'webgpu') {
    if (!WEBGPU_METHOD_IDS.includes(id)) throw new UsageError(`unknown WebGPU method '${id}' (known: ${WEBGPU_METHOD_IDS.join(', ')})`);
  } else if (!WEBGL_METHOD_IDS.includes(id)) {
    throw new UsageError(`unknown method '${id}' (known: ${WEBGL_METHOD_IDS.join(', ')})`);
  }
}
