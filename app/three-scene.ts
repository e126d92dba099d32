// The project's scenes as three.js meshes, shared by the three.js test page (three.html) and
// the three.js benchmark (bench-three.html), so that both draw exactly what render.html draws
// (the same models, normalisation and model matrices) and their pixels compare with the
// project's own methods.
import * as THREE from 'three';
import { mat4 } from 'gl-matrix';
import type { CameraState } from '../src/core/camera';
import type { SceneObject } from '../src/core/scene';

/**
 * The project's `position` shading as vertex colours: clamp(p * 0.5 + 0.5) of the model-space
 * position (the shader of the project's methods computes the same per fragment; colours are
 * affine in p inside the clamp, so interpolating them per vertex gives the same value).
 */
export function positionColours(positions: Float32Array): Float32Array {
  const colours = new Float32Array(positions.length);
  for (let i = 0; i < colours.length; i++) colours[i] = Math.min(1, Math.max(0, positions[i] * 0.5 + 0.5));
  return colours;
}

/**
 * The material of the project's `position` shading: vertex colours, premultiplied by alpha,
 * blended ONE, ONE_MINUS_SRC_ALPHA (three's NormalBlending with premultipliedAlpha), no depth
 * test. `side` and `forceSinglePass` choose how three draws it: FrontSide (one draw, back
 * faces culled), DoubleSide (back faces, then front faces) or DoubleSide in one pass.
 */
export function positionMaterial(alpha: number, side: THREE.Side, forceSinglePass: boolean): THREE.MeshBasicMaterial {
  return new THREE.MeshBasicMaterial({
    vertexColors: true, transparent: true, opacity: alpha, premultipliedAlpha: true, blending: THREE.NormalBlending,
    depthTest: false, depthWrite: false, side, forceSinglePass,
  });
}

/** One scene object as a THREE.Mesh: its model's positions, normals and position colours, its model matrix. */
export function threeMeshOf(o: SceneObject, material: THREE.Material): THREE.Mesh {
  const m = o.model.mesh;
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(m.positions, 3));
  g.setAttribute('normal', new THREE.BufferAttribute(m.normals, 3));
  g.setAttribute('color', new THREE.BufferAttribute(positionColours(m.positions), 3));
  g.setIndex(new THREE.BufferAttribute(m.indices, 1));
  const mesh = new THREE.Mesh(g, material);
  mesh.name = o.name;
  mesh.matrixAutoUpdate = false;
  mesh.matrix.fromArray(o.modelMatrix);
  return mesh;
}

/** The project's camera (view and projection matrices) set on a three camera, which then must not update them itself. */
export function setCameraMatrices(camera: THREE.PerspectiveCamera, cam: CameraState): void {
  camera.matrixAutoUpdate = false;
  camera.matrixWorldAutoUpdate = false;
  camera.matrixWorldInverse.fromArray(cam.view);
  camera.matrixWorld.fromArray(mat4.invert(mat4.create(), cam.view)!);
  camera.projectionMatrix.fromArray(cam.projection);
  camera.projectionMatrixInverse.copy(camera.projectionMatrix).invert();
}
