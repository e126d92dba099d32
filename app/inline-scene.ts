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
