// The "assembly" scene: static parts nested inside and through one another, where ordering
// whole objects by their centres (octosort's per-object order) is wrong from most views and only
// a scene-scale order (core/scene-tree) is exact.
//
// World space, Y up; every part is a normalised model (in [-1, 1]^3) placed by
// translate * rotate * scale:
//   housing  the smooth sponge, scale 1.6 at the origin: a transparent box with holes around
//            everything else (its centre is the scene's, so by centre it sorts first or last
//            against every inner part, always wrong for half of what it covers);
//   core     the sphere, scale 0.7, at the origin: fully inside the housing, same centre;
//   spout    the teapot, scale 0.75, pushed through the core and touching the housing;
//   rabbit   the bunny, scale 0.55, sunk into the core from the other side.
// The core, the spout and the rabbit interpenetrate (the partition's intersection cut makes
// them orderable); rotations keep no part axis-aligned (the kd-tree's planes are not the parts'
// faces).
import { mat4, quat } from 'gl-matrix';
import type { Model } from '../mesh';
import type { Scene, SceneObject } from '../scene';
import type { Mat4, Vec3 } from '../vec';
import { MODEL_BOUNDING_RADIUS } from './default-scene';

interface Part {
  readonly centre: Vec3;
  readonly euler: Vec3;
  readonly scale: number;
}

const PARTS: Readonly<Record<'housing' | 'core' | 'spout' | 'rabbit', Part>> = {
  housing: { centre: [0, 0, 0], euler: [15, 30, 5], scale: 1.6 },
  core: { centre: [0, 0, 0], euler: [20, 35, 0], scale: 0.7 },
  spout: { centre: [0.55, 0.1, 0.15], euler: [0, -35, 10], scale: 0.75 },
  rabbit: { centre: [-0.5, -0.2, -0.25], euler: [-10, 60, 0], scale: 0.55 },
};

/** translate(centre) * rotate(euler, degrees, X then Y then Z) * scale. */
export function assemblyPartMatrix(p: Part): Mat4 {
  const q = quat.fromEuler(quat.create(), p.euler[0], p.euler[1], p.euler[2]);
  return mat4.fromRotationTranslationScale(mat4.create(), q, p.centre, [p.scale, p.scale, p.scale]) as Mat4;
}

/** The assembly scene from its four models (sponge, sphere, teapot, bunny). */
export function assemblyScene(models: { sponge: Model; sphere: Model; teapot: Model; bunny: Model }): Scene {
  const model = { housing: models.sponge, core: models.sphere, spout: models.teapot, rabbit: models.bunny };
  const objects: SceneObject[] = (['housing', 'core', 'spout', 'rabbit'] as const).map((name) => ({
    name,
    model: model[name],
    modelMatrix: assemblyPartMatrix(PARTS[name]),
  }));
  let radius = 0;
  for (const name of Object.keys(PARTS) as (keyof typeof PARTS)[]) {
    const p = PARTS[name];
    radius = Math.max(radius, Math.hypot(...p.centre) + p.scale * MODEL_BOUNDING_RADIUS);
  }
  return { name: 'assembly', objects, radius };
}
