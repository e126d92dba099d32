/** What a scene partition is built from: a mesh handle (compared by identity) and its placement. */
export interface SceneSetObject<M> {
  readonly mesh: M;
  readonly modelMatrix: ArrayLike<number>;
}

/**
 * The set of objects a scene partition was built for: each object's mesh and a COPY of its
 * model matrix (a caller may change a matrix in place; the copy is what the tree holds).
 * `matches` is the per-frame "same static scene?" test: identity of the meshes and equality of
 * the 16 matrix values, in any order, allocating nothing (the in-order case, every frame of a
 * static scene, is one pass; another order falls back to matching each object to an unused
 * equal one, at most 48 x 48 comparisons).
 */
export class SceneSet<M> {
  readonly meshes: readonly M[];
  /** 16 floats per object, in `meshes` order (the tree's object ids). */
  readonly matrices: Float32Array;
  private readonly used: Uint8Array;

  constructor(objects: readonly SceneSetObject<M>[]) {
    this.meshes = objects.map((o) => o.mesh);
    this.matrices = new Float32Array(16 * objects.length);
    objects.forEach((o, k) => this.matrices.set(o.modelMatrix, 16 * k));
    this.used = new Uint8Array(objects.length);
  }

  get size(): number {
    return this.meshes.length;
  }

  /** Object k's model matrix as built (a view into `matrices`). */
  matrix(k: number): Float32Array {
    return this.matrices.subarray(16 * k, 16 * k + 16);
  }

  matches(objects: readonly SceneSetObject<M>[]): boolean {
    const n = this.meshes.length;
    if (objects.length !== n) return false;
    let inOrder = true;
    for (let k = 0; k < n && inOrder; k++) inOrder = this.same(k, objects[k]);
    if (inOrder) return true;
    this.used.fill(0);
    for (const o of objects) {
      let found = -1;
      for (let k = 0; k < n && found < 0; k++) if (!this.used[k] && this.same(k, o)) found = k;
      if (found < 0) return false;
      this.used[found] = 1;
    }
    return true;
  }

  private same(k: number, o: SceneSetObject<M>): boolean {
    if (this.meshes[k] !== o.mesh) return false;
    const m = o.modelMatrix, base = 16 * k;
    // Compared as float32, the precision the copy holds (a float64 matrix rounds the same way each frame).
    for (let i = 0; i < 16; i++) if (this.matrices[base + i] !== Math.fround(m[i])) return false;
    return true;
  }
}
