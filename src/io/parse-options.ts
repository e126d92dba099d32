// What every format reader is given beside the file's bytes.

export interface ParseOptions {
  /**
   * Called with what a reader skipped or changed while the mesh is still fine to draw (e.g.
   * "2 animations, 1 camera ignored"), each message prefixed with the file name.
   */
  onNotice?: (notice: string) => void;
  /** Bytes a load may use (see budget.ts for what is counted). Default DEFAULT_MEMORY_BUDGET. */
  memoryBudget?: number;
}
