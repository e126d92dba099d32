import type { Scene } from '../core/scene';
import type { GlContext } from '../gl/context';
import { GpuMesh } from '../gl/gpu-mesh';
import type { RenderObject, TransparencyMethod } from './types';

/**
 * A scene uploaded to one context: one GpuMesh per distinct model (a model placed twice is
 * uploaded once), and the render objects that place them.
 */
export class GpuScene {
  readonly objects: RenderObject[];
  private readonly meshes: GpuMesh[];

  constructor(readonly ctx: GlContext, readonly scene: Scene) {
    const byModel = new Map<object, GpuMesh>();
    this.objects = scene.objects.map((o) => {
      let mesh = byModel.get(o.model);
      if (!mesh) {
        mesh = new GpuMesh(ctx, o.model);
        byModel.set(o.model, mesh);
      }
      return { name: o.name, mesh, modelMatrix: o.modelMatrix };
    });
    this.meshes = [...byModel.values()];
  }

  get triangleCount(): number {
    return this.objects.reduce((n, o) => n + o.mesh.triangleCount, 0);
  }

  get byteLength(): number {
    return this.meshes.reduce((n, m) => n + m.byteLength, 0);
  }

  prepare(method: TransparencyMethod): void {
    for (const m of this.meshes) method.prepare(m);
  }

  /** Lets a method free what it prepared for these meshes (before dispose, when it outlives the scene). */
  release(method: TransparencyMethod): void {
    for (const m of this.meshes) method.release(m);
  }

  dispose(): void {
    for (const m of this.meshes) m.dispose();
  }
}
