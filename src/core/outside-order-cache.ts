import { OUTSIDE_ORDER_COUNT } from './orders';

/**
 * A few of a mesh's 18 outside orders kept resident, for meshes whose full set would not
 * fit the GPU memory budget (orders.ts, OUTSIDE_ALL_MAX_BYTES): a 1M-triangle mesh needs
 * 216 MB for all 18 with 32-bit indices, but a camera sits in one face or edge region at a
 * time, so two slots (24 MB) hold the current region's order and the last one.
 *
 * An order that is not resident is requested (`load`, asynchronous: a worker sorts 1M
 * triangles in about 50 ms, which would be a visible stall on the page's thread) and the
 * frame draws the octant passes meanwhile: the image is the same, only the work differs.
 * One build is in flight at a time; while it runs, requests for other orders are dropped
 * and come again on a later frame if the camera is still there, so orbiting quickly builds
 * only the orders the camera stops at. A finished order goes to a free slot, else to the
 * least recently used one (`upload` writes it to the GPU).
 *
 * Pure bookkeeping: no GL, no timers, so Node tests drive it with their own promises.
 */
export class OutsideOrderCache {
  /** slotOf[k]: the slot holding outside order k, or -1. */
  private readonly slotOf = new Int8Array(OUTSIDE_ORDER_COUNT).fill(-1);
  /** directionIn[slot]: the outside order held there, or -1 (free). */
  private readonly directionIn: Int8Array;
  private readonly lastUsed: Float64Array;
  private clock = 0;
  private pending = -1;
  private failed: string | null = null;
  private disposed = false;
  /** Builds finished and uploaded so far (for the counters and tests). */
  builds = 0;

  constructor(
    readonly slotCount: number,
    private readonly load: (k: number) => Promise<Uint32Array>,
    private readonly upload: (slot: number, indices: Uint32Array) => void,
    private readonly onError: (message: string) => void = () => {},
  ) {
    if (!Number.isInteger(slotCount) || slotCount < 1 || slotCount > OUTSIDE_ORDER_COUNT) {
      throw new RangeError(`outside order cache: ${slotCount} slots, expected 1..${OUTSIDE_ORDER_COUNT}`);
    }
    this.directionIn = new Int8Array(slotCount).fill(-1);
    this.lastUsed = new Float64Array(slotCount);
  }

  /**
   * The slot holding outside order k, or -1 when it is not resident (it is then requested,
   * unless another build is in flight or building has failed before).
   */
  lookup(k: number): number {
    const slot = this.slotOf[k];
    if (slot >= 0) {
      this.lastUsed[slot] = ++this.clock;
      return slot;
    }
    if (this.pending < 0 && this.failed === null && !this.disposed) this.request(k);
    return -1;
  }

  /** The order being built, or -1. */
  get inFlight(): number {
    return this.pending;
  }

  /** The outside orders resident now, by slot (-1 = free). */
  get resident(): readonly number[] {
    return Array.from(this.directionIn);
  }

  /** Why building stopped (the first failure), or null. */
  get error(): string | null {
    return this.failed;
  }

  dispose(): void {
    this.disposed = true;
  }

  private request(k: number): void {
    this.pending = k;
    this.load(k).then(
      (indices) => {
        this.pending = -1;
        if (this.disposed) return;
        const slot = this.victim();
        const old = this.directionIn[slot];
        if (old >= 0) this.slotOf[old] = -1;
        try {
          this.upload(slot, indices);
        } catch (e) {
          this.fail(e);
          this.directionIn[slot] = -1;
          return;
        }
        this.directionIn[slot] = k;
        this.slotOf[k] = slot;
        this.lastUsed[slot] = ++this.clock;
        this.builds++;
      },
      (e: unknown) => {
        this.pending = -1;
        if (!this.disposed) this.fail(e);
      },
    );
  }

  /** A free slot, else the least recently used one. */
  private victim(): number {
    let best = 0;
    for (let s = 0; s < this.slotCount; s++) {
      if (this.directionIn[s] < 0) return s;
      if (this.lastUsed[s] < this.lastUsed[best]) best = s;
    }
    return best;
  }

  /** Stops requesting: the octant passes stay correct, so a failure costs only speed. */
  private fail(e: unknown): void {
    this.failed = e instanceof Error ? e.message : String(e);
    this.onError(`outside orders: ${this.failed}; drawing octant passes instead`);
  }
}
