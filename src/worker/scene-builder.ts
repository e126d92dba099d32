import { buildSceneTree, type SceneTree } from '../core/scene-tree/build';
import { checkSceneObjects } from '../core/scene-tree/check-input';
import type { SceneTreeObject } from '../core/scene-tree/world-geometry';
import { OctosortWorker, type WorkerSceneOptions } from './client';

/** Builds a scene's partition somewhere (a worker, or this thread). */
export type SceneTreeBuilder = (objects: readonly SceneTreeObject[], options: WorkerSceneOptions) => Promise<SceneTree>;

/**
 * A scene builder over one module worker made by `makeWorker` on first use. Where Worker does
 * not exist, or the worker fails to load (a content security policy, a bundler that did not
 * emit it), the build runs on this thread instead, with one warning; a build that fails for
 * its input (the worker answered) rejects with the worker's message and is not rerun.
 */
export function workerSceneBuilder(makeWorker: () => Worker, label: string): SceneTreeBuilder {
  let worker: OctosortWorker | null = null;
  let failed = typeof Worker === 'undefined';
  return async (objects, options) => {
    if (!failed && !worker) {
      try {
        worker = new OctosortWorker(makeWorker());
      } catch (e) {
        failed = true;
        console.warn(`${label}: no worker (${(e as Error).message}); the scene is built on the page's thread`);
      }
    }
    if (!failed && worker) {
      try {
        return await worker.buildScene(objects, options);
      } catch (e) {
        if (!worker.failureReason) throw e;
        failed = true;
        console.warn(`${label}: the worker is unavailable (${worker.failureReason}); the scene is built on the page's thread`);
      }
    }
    return mainThreadSceneBuilder(objects, options);
  };
}

/** The build on this thread, with the same checks and progress as the worker's. */
export const mainThreadSceneBuilder: SceneTreeBuilder = async (objects, options) => {
  checkSceneObjects(objects, options);
  return buildSceneTree(objects, options);
};
