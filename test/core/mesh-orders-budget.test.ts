// buildMeshOrders' memory budget: the need is computed from the counts before anything is
// allocated, from the rank-table figures (meshOrdersBuildBytes), and the message says the need,
// what stays, the budget and what to try. A 5M-triangle input is refused without being built.
import { describe, expect, it } from 'vitest';
import { buildMeshOrders, MeshOrdersBudgetError, meshOrdersBuildBytes, meshOrdersBytes } from '../../src/core/mesh-orders';

const mb = (n: number) => `${Math.round(n / 1e6).toLocaleString('en-US')} MB`;

describe('the orders memory budget', () => {
  it('refuses a build over it with the rank-table figures, before allocating', () => {
    const T = 5_000_000, V = 100_000;
    // Degenerate triangles of vertex 0: never built, only counted.
    const input = { positions: new Float32Array(3 * V), indices: new Uint32Array(3 * T) };
    for (const indexData of ['ranks', 'expanded'] as const) {
      const options = { outside: 'auto', indexData } as const;
      const need = meshOrdersBuildBytes(T, V, options);
      let error: unknown;
      try {
        buildMeshOrders(input, { ...options, memoryBudget: need - 1 });
      } catch (e) {
        error = e;
      }
      expect(error).toBeInstanceOf(MeshOrdersBudgetError);
      const e = error as MeshOrdersBudgetError;
      expect(e.neededBytes).toBe(need);
      expect(e.message).toContain(`the orders of 5,000,000 triangles need about ${mb(need)} to build (${mb(meshOrdersBytes(T, V, options))} kept), over the ${mb(need - 1)} memory budget`);
      expect(e.message.length).toBeLessThan(400);
      if (indexData === 'expanded') expect(e.message).toContain("indexData: 'ranks'");
    }
    // Rank tables: 64 B kept + 36 B of scratch per triangle; expanded keeps 96 B more.
    expect(meshOrdersBuildBytes(T, V, { outside: 'off' })).toBe(100 * T);
    expect(meshOrdersBuildBytes(T, V, { outside: 'off', indexData: 'expanded' })).toBe(196 * T);
    // With the outside orders (small meshes) the tip says to leave them out.
    expect(() => buildMeshOrders({ positions: new Float32Array(9), indices: new Uint32Array(3) }, { outside: 'all', memoryBudget: 10 })).toThrow(/outside: 'off'/);
  });
});
