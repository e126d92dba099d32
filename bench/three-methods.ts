// The three.js benchmark's rows (bench/three-harness.ts), importable without three itself (the CLI).
/**
 * three:single   the unit: each mesh drawn once by three, FrontSide (back faces culled), file order
 * three:unsorted DoubleSide in one pass (forceSinglePass), file order: octosort's fragment work, unordered
 * three:double   three's DoubleSide: back faces, then front faces (two draws per mesh)
 * three:octosort the DoubleSide material through octosort/three
 */
export const THREE_METHODS = ['three:single', 'three:unsorted', 'three:double', 'three:octosort'] as const;
export type ThreeMethod = (typeof THREE_METHODS)[number];
/** The row every three.js ratio is taken to: each mesh drawn once by three, FrontSide, file order. */
export const THREE_UNIT: ThreeMethod = 'three:single';
