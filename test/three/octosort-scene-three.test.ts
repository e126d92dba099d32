// octosort/three's OctosortScene without a GL context (Node): what it refuses before anything
// changes, what it does to the group once its tree is built (on this thread), and dispose().
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { scenePieceLayout } from '../../src/core/scene-tree/pieces';
import { MAX_SCENE_MESHES, OctosortScene, octosortScene } from '../../src/three/index';
import { SCENE_PIECE_VERTEX_LAYOUT } from '../../src/webgl/scene-pieces';

function box(x: number, material?: THREE.Material): THREE.Mesh {
  const m = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1, 2, 2, 2), material ?? new THREE.MeshBasicMaterial({ color: 0xff0000, transparent: true, opacity: 0.5, depthWrite: false }));
  m.position.x = x;
  return m;
}

describe('OctosortScene', () => {
  it('draws a group as one object once the tree is built, hides the meshes, and gives them back on dispose', async () => {
    const group = new THREE.Group();
    const tilted = box(0.5);
    tilted.rotation.set(0.3, 0.4, 0);
    group.add(box(0), tilted, box(3));
    const s = await octosortScene(group, { worker: false, leafTriangles: 64 });
    expect(s.sceneTree!.objectCount).toBe(3);
    expect(s.sceneTree!.report.intersectingPairs).toBeGreaterThan(0);
    expect(group.children).toContain(s.object);
    expect(s.meshes.every((m) => !m.visible)).toBe(true);
    // No index on three's side: SceneDrawer owns the orders' index buffer; three draws 0 vertices.
    expect(s.object.geometry.index).toBeNull();
    expect(s.object.geometry.drawRange.count).toBe(0);
    // Raster-neutral by default: the piece stream (scenePieceVertexData's layout), edge tests included.
    const layout = scenePieceLayout(s.sceneTree!);
    expect(layout.pieceCount).toBeGreaterThan(0);
    const g = s.object.geometry;
    expect(g.getAttribute('octosortObject').count).toBe(layout.vertexCount);
    for (const name of ['position', 'normal', 'octosortWorld', 'octosortObject', 'octosortPieceEdge0', 'octosortPieceEdge1', 'octosortPieceEdge2']) {
      const a = g.getAttribute(name) as THREE.InterleavedBufferAttribute;
      expect(a.isInterleavedBufferAttribute, name).toBe(true);
      expect(a.data.stride, name).toBe(SCENE_PIECE_VERTEX_LAYOUT.floats);
    }
    expect(s.object.material.defines.OCTOSORT_OBJECTS).toBe(3);
    expect(s.object.material.defines.OCTOSORT_SCENE_PIECES).toBe(1);
    s.dispose();
    s.dispose();
    expect(group.children).not.toContain(s.object);
    expect(group.children.every((m) => m.visible)).toBe(true);
    // raster 'retess': the cut triangles' own vertices, no piece attributes or define.
    const r = await octosortScene(group, { worker: false, leafTriangles: 64, raster: 'retess' });
    expect(r.object.geometry.getAttribute('octosortObject').count).toBe(r.sceneTree!.vertexCount);
    expect(r.object.geometry.getAttribute('octosortPieceEdge0')).toBeUndefined();
    expect(r.object.material.defines.OCTOSORT_SCENE_PIECES).toBeUndefined();
    r.dispose();
    // wholeOutside: by default a second object holding the one-cell tree ('both' with retess,
    // 'one' with neutral: its own geometry, the same material), none with 'off'; dispose removes both.
    expect(r.wholeObject).not.toBeNull();
    expect(r.wholeSceneTree!.cells.length).toBe(1);
    const off = await octosortScene(group, { worker: false, leafTriangles: 64, wholeOutside: 'off' });
    expect(off.wholeObject).toBeNull();
    off.dispose();
    const w = await octosortScene(group, { worker: false, leafTriangles: 64, wholeOutside: 'both' });
    expect(w.sceneTree!.cells.length).toBeGreaterThan(1);
    expect(w.wholeSceneTree!.cells.length).toBe(1);
    expect(w.wholeSceneTree!.report.partsSplit).toBe(0);
    expect(group.children).toContain(w.wholeObject);
    expect(w.wholeObject!.material).toBe(w.object.material);
    expect(w.wholeObject!.geometry.getAttribute('octosortObject').count).toBe(scenePieceLayout(w.wholeSceneTree!).vertexCount);
    expect(w.wholeObject!.geometry.drawRange.count).toBe(0);
    w.dispose();
    expect(group.children).not.toContain(w.wholeObject);
    expect(group.children).toHaveLength(3);
  });

  it('refuses what it cannot draw, with the reason, before anything changes', async () => {
    expect(() => new OctosortScene(new THREE.Group())).toThrow(/the group holds no meshes/);
    const many = new THREE.Group();
    for (let i = 0; i <= MAX_SCENE_MESHES; i++) many.add(box(i * 2));
    expect(() => new OctosortScene(many, { worker: false })).toThrow(/49 meshes, at most 48/);
    const mixed = new THREE.Group();
    mixed.add(box(0), box(2, new THREE.MeshBasicMaterial({ transparent: true, blending: THREE.AdditiveBlending })));
    expect(() => new OctosortScene(mixed, { worker: false })).toThrow(/mesh 1's material has blending = 2, mesh 0's 1/);
    const raw = new THREE.Group();
    raw.add(box(0));
    expect(() => new OctosortScene(raw, { worker: false, material: new THREE.ShaderMaterial() })).toThrow(/needs glslVersion: THREE.GLSL3/);
    expect(() => new OctosortScene(raw, { worker: false, raster: 'exact' as 'neutral' })).toThrow(/raster 'exact' must be 'neutral' or 'retess'/);
    expect(() => new OctosortScene(raw, { worker: false, wholeOutside: 'on' as 'one' })).toThrow(/wholeOutside 'on' must be 'off', 'both' or 'one'/);
    expect(() => new OctosortScene(raw, { worker: false, raster: 'retess', wholeOutside: 'one' })).toThrow(/wholeOutside 'one' needs raster 'neutral'/);
    const bad = new THREE.Group();
    const b = box(0);
    (b.geometry.getAttribute('position').array as Float32Array)[4] = NaN;
    bad.add(b);
    await expect(octosortScene(bad, { worker: false })).rejects.toThrow(/object 0 has a non-finite position \(NaN at vertex 1\)/);
    expect(b.visible).toBe(true);
    expect(bad.children).toEqual([b]);
  });
});
