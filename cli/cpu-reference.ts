// The CPU reference images of `octosort quality --cpu-check`, kept so that runs which differ
// only in their methods or truth (the same scene, views, size, alpha and background) render
// each view on the CPU once: the CPU renderer costs seconds per view at 256x256, the browser
// renders a fraction of that. The caller opts in by passing one instance to those runs
// (QualityOptions.cpuReferences); nothing is cached between runs otherwise.
import { createHash } from 'node:crypto';
import type { RenderRequest } from '../app/render-api';
import type { RgbaImage } from '../src/core/image';
import type { Scene } from '../src/core/scene';

/** What a CPU reference image depends on besides the scene (the view as the truth's page computed it). */
export interface CpuReferenceView {
  view: ArrayLike<number>;
  projection: ArrayLike<number>;
  width: number;
  height: number;
  alpha: number;
  background: readonly [number, number, number];
}

export class CpuReferenceImages {
  private readonly scenes = new Map<string, Promise<Scene>>();
  private readonly images = new Map<string, RgbaImage>();
  /** CPU renders made (not reused) through this instance. */
  rendered = 0;

  /** The scene as `load` builds it, once per scene (a file is told apart by its bytes' hash, not its name). */
  scene(scene: Pick<RenderRequest, 'scene' | 'file'>, load: () => Promise<Scene>): Promise<Scene> {
    const key = sceneKey(scene);
    let s = this.scenes.get(key);
    if (!s) {
      s = load();
      this.scenes.set(key, s);
      // A failed load is not kept: the next run reports its own error.
      s.catch(() => this.scenes.delete(key));
    }
    return s;
  }

  /** The image `render` makes for this scene and view, rendered only the first time. */
  image(scene: Pick<RenderRequest, 'scene' | 'file'>, v: CpuReferenceView, render: () => RgbaImage): RgbaImage {
    // The matrices as the page returned them (exact numbers): a view renders again if any differs.
    const key = JSON.stringify([sceneKey(scene), Array.from(v.view), Array.from(v.projection), v.width, v.height, v.alpha, v.background]);
    let image = this.images.get(key);
    if (!image) {
      image = render();
      this.rendered++;
      this.images.set(key, image);
    }
    return image;
  }
}

function sceneKey(s: Pick<RenderRequest, 'scene' | 'file'>): string {
  return s.file ? `file:${s.file.name}:${createHash('sha256').update(s.file.base64).digest('hex')}` : `scene:${s.scene}`;
}
