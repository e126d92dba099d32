import type { Model } from '../core/mesh';
import { createBufferWith } from './buffers';

let nextId = 1;

/**
 * A model on one WebGPU device. Positions and normals are separate tightly packed float32x3
 * buffers (vertex input locations 0 and 1, and storage for the methods that pull vertices in
 * compute or by index: abuffer, gpusort, which read them as array<f32>, 3 per vertex). The
 * stored-order indices are uint32 with INDEX and STORAGE usage: storage buffers have no
 * 16-bit type, and keeping one copy serves both (12 bytes per triangle).
 * The CPU model is kept, so a lost device's meshes are rebuilt from it (WebGpuScene).
 */
export class WebGpuMesh {
  readonly id = nextId++;
  readonly positions: GPUBuffer;
  readonly normals: GPUBuffer;
  readonly indices: GPUBuffer;
  readonly triangleCount: number;
  readonly vertexCount: number;

  constructor(readonly device: GPUDevice, readonly model: Model) {
    const { positions, normals, indices } = model.mesh;
    this.vertexCount = positions.length / 3;
    this.triangleCount = indices.length / 3;
    const label = `mesh:${model.name}#${this.id}`;
    const vertexUsage = GPUBufferUsage.VERTEX | GPUBufferUsage.STORAGE;
    this.positions = createBufferWith(device, `${label}:positions`, positions, vertexUsage);
    this.normals = createBufferWith(device, `${label}:normals`, normals, vertexUsage);
    this.indices = createBufferWith(device, `${label}:indices`, indices, GPUBufferUsage.INDEX | GPUBufferUsage.STORAGE);
  }

  get byteLength(): number {
    return this.positions.size + this.normals.size + this.indices.size;
  }

  setVertexBuffers(pass: GPURenderPassEncoder): void {
    pass.setVertexBuffer(0, this.positions);
    pass.setVertexBuffer(1, this.normals);
  }

  destroy(): void {
    this.positions.destroy();
    this.normals.destroy();
    this.indices.destroy();
  }
}

/** The vertex input layout matching WebGpuMesh (shade.wgsl's VertexIn). */
export const MESH_VERTEX_BUFFERS: GPUVertexBufferLayout[] = [
  { arrayStride: 12, attributes: [{ shaderLocation: 0, offset: 0, format: 'float32x3' }] },
  { arrayStride: 12, attributes: [{ shaderLocation: 1, offset: 0, format: 'float32x3' }] },
];
