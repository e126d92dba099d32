import { mat4 } from 'gl-matrix';
import { prepareModel } from '../src/core/mesh';
import type { Scene } from '../src/core/scene';
import type { RenderRequest } from './render-api';

/** A request's hand-made geometry as a Scene (used as given: no centring or scaling). */
export function inlineScene(inline: NonNullable<RenderRequest['inline']>): Scene {
  const objects = inline.models.map((m) => ({
    name: m.name,
    model: prepareModel(m.name, 'inline', { positions: m.positions, indices: m.indices }, { keepUnits: true }),
    modelMatrix: m.modelMatrix ? new Float32Array(m.modelMatrix) : (mat4.create() as Float32Array),
  }));
  return { name: 'inline', objects, radius: inline.radius };
}

let last: { key: string; scene: Scene } | null = null;

/**
 * inlineScene, but the same Scene (the same model objects) for a request whose geometry equals
 * the last inline request's. The pages still upload and free an inline scene per request; what
 * this keeps is the CPU models, so the page-wide scene-tree cache (src/methods/scene-tree-cache.ts,
 * keyed by mesh identity) can hand a scope=scene method the tree built for the same geometry a
 * request earlier, while the collector has not taken it, instead of building it again (seconds
 * per build with the cross-part split). One scene at most is kept (the last).
 */
export function lastInlineScene(inline: NonNullable<RenderRequest['inline']>): Scene {
  const key = JSON.stringify(inline);
  if (last?.key !== key) last = { key, scene: inlineScene(inline) };
  return last.scene;
}
