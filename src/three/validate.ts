import { GLSL3, type BufferGeometry, type Material, type Mesh, type Object3D } from 'three';
import { OctosortThreeError } from './errors';

/**
 * Refuses, before anything changes, every mesh octosort would draw wrongly: octosort needs
 * a static triangle mesh with one material that three draws in its ordinary transparent pass.
 */
export function validateMesh(object: Object3D, label: string): asserts object is Mesh<BufferGeometry, Material> {
  const o = object as Partial<Mesh> & Record<string, unknown>;
  if (o.isInstancedMesh) throw new OctosortThreeError(`${label}: InstancedMesh is not supported: each instance sees the camera from its own place, so each needs its own plan and draw; use one Mesh per instance (they may share one geometry)`);
  if (o.isBatchedMesh) throw new OctosortThreeError(`${label}: BatchedMesh is not supported (three draws it with its own multi-draw); use one Mesh per object`);
  if (o.isSkinnedMesh) throw new OctosortThreeError(`${label}: a SkinnedMesh moves its vertices every frame; octosort's orders are precomputed for a static mesh`);
  if (!o.isMesh) throw new OctosortThreeError(`${label}: not a THREE.Mesh (points, lines and sprites have no triangles to order)`);
  const geometry = o.geometry as BufferGeometry | undefined;
  if (!geometry || !(geometry as { isBufferGeometry?: boolean }).isBufferGeometry) throw new OctosortThreeError(`${label}: the mesh has no BufferGeometry`);
  const material = o.material as Material | Material[];
  if (Array.isArray(material)) throw new OctosortThreeError(`${label}: a mesh with several materials (geometry groups) is not supported; octosort draws its own index ranges with one material`);
  validateGeometry(geometry, label);
  validateMaterial(material, label);
}

function validateGeometry(g: BufferGeometry, label: string): void {
  const morphs = Object.values(g.morphAttributes).filter((list) => list.length > 0);
  if (morphs.length > 0) throw new OctosortThreeError(`${label}: the geometry has morph targets; octosort's orders are precomputed for a static mesh`);
  const position = g.getAttribute('position');
  if (!position) throw new OctosortThreeError(`${label}: the geometry has no 'position' attribute`);
  if (position.itemSize !== 3) throw new OctosortThreeError(`${label}: 'position' has ${position.itemSize} components per vertex, octosort needs 3`);
  if (position.count === 0) throw new OctosortThreeError(`${label}: the geometry has no vertices`);
  const n = g.index ? g.index.count : position.count;
  if (n === 0 || n % 3 !== 0) throw new OctosortThreeError(`${label}: ${g.index ? 'the index' : 'the non-indexed position attribute'} holds ${n} vertices, not whole triangles`);
  if (g.drawRange.start !== 0 || g.drawRange.count !== Infinity) throw new OctosortThreeError(`${label}: the geometry has a draw range (${g.drawRange.start}, ${g.drawRange.count}); octosort orders and draws the whole geometry (make a geometry of the part)`);
}

function validateMaterial(m: Material, label: string): void {
  const x = m as Material & { wireframe?: boolean; transmission?: number; isNodeMaterial?: boolean; isRawShaderMaterial?: boolean; glslVersion?: string | null };
  if (x.isNodeMaterial) throw new OctosortThreeError(`${label}: node materials belong to WebGPURenderer; octosort/three draws with WebGLRenderer's materials`);
  if (x.wireframe) throw new OctosortThreeError(`${label}: a wireframe material draws lines, not triangles`);
  if ((x.transmission ?? 0) > 0) throw new OctosortThreeError(`${label}: a material with transmission is drawn by three in its own pass over a copy of the opaque scene, which octosort cannot order; use opacity instead (transmission 0)`);
  if (x.isRawShaderMaterial && x.glslVersion !== GLSL3) throw new OctosortThreeError(`${label}: a RawShaderMaterial needs glslVersion: THREE.GLSL3 (octosort's chunks are GLSL ES 3.00)`);
}
