import type { Scene } from '../core/scene';
import { WebGpuMesh } from './mesh';
import type { WebGpuMethod, WebGpuObject } from './types';

/**
 * A scene uploaded to one device: one WebGpuMesh per distinct model, and the objects that
 * place them (as GpuScene does for WebGL2). After a device loss, make a new one from the
 * same Scene on the restored device.
 */
export class WebGpuScene {
  readonly objects: WebGpuObject[];
  private readonly meshes: WebGpuMesh[];

  constructor(readonly device: GPUDevice, readonly scene: Scene) {
    const byModel = new Map<object, WebGpuMesh>();
    this.objects = scene.objects.map((o) => {
      let mesh = byModel.get(o.model);
      if (!mesh) {
        mesh = new WebGpuMesh(device, o.model);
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

  prepare(method: WebGpuMethod): void {
    for (const m of this.meshes) method.prepare(m);
  }

  release(method: WebGpuMethod): void {
    for (const m of this.meshes) method.release(m);
  }

  destroy(): void {
    for (const m of this.meshes) m.destroy();
  }
}
