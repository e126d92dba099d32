// Stress meshes as scene names ('stress:KIND[:SEED]'), so `octosort quality --scene` and the
// render page measure them like any built-in.
import { describe, expect, it } from 'vitest';
import { stressModel } from '../../src/core/scenes/stress';
import { prepareMesh } from '../../src/core/split/index';
import { loadScene, stressSceneModel } from '../../src/io/scenes';

describe('stress scene names', () => {
  it('load the seeded stress mesh, seed 1 by default', async () => {
    const scene = await loadScene('stress:boxes');
    expect(scene.objects).toHaveLength(1);
    expect(scene.objects[0].model.mesh.indices).toEqual(stressModel('boxes', 1).mesh.indices);
    expect(stressSceneModel('stress:blobs:3').mesh.positions).toEqual(stressModel('blobs', 3).mesh.positions);
  });

  it('carry the split for raster-neutral drawing when prepared', async () => {
    const m = (await loadScene('stress:boxes', undefined, { prepare: 'all' })).objects[0].model as import('../../src/core/prepared-model').PreparedModel;
    expect(m.pieces?.source.length).toBe(m.mesh.indices.length / 3);
    expect(m.pieces?.reference?.length).toBe(m.mesh.indices.length * 2);
    expect(m.pieces?.original.indices.length).toBe(24 * 3);
  });

  it('pass riskOutsideOrders to the split (the outside orders counted in the risk test)', async () => {
    const withOutside = (await loadScene('stress:boxes', undefined, { prepare: 'all', riskOutsideOrders: true })).objects[0].model.mesh;
    const octant = (await loadScene('stress:boxes', undefined, { prepare: 'all', riskOutsideOrders: false })).objects[0].model.mesh;
    const raw = stressModel('boxes', 1).mesh;
    expect(withOutside.indices).toEqual(prepareMesh(raw, { mode: 'all', riskOutsideOrders: true }).mesh.indices);
    expect(octant.indices).toEqual(prepareMesh(raw, { mode: 'all', riskOutsideOrders: false }).mesh.indices);
    // The boxes are a mesh where the outside orders add splits, so the option really arrived.
    expect(withOutside.indices.length).toBeGreaterThan(octant.indices.length);
  });

  it('name a bad kind or seed', () => {
    expect(() => stressSceneModel('stress:cube')).toThrow(/stress kind 'cube' is not one of thin-shell/);
    expect(() => stressSceneModel('stress:boxes:x')).toThrow(/seed 'x' is not an integer/);
  });
});
