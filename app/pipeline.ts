// What the GPU holds for the demo: the current scene's meshes, the chosen method and, while
// the compare view is on, the ground-truth method. A scene change rebuilds the methods too:
// methods keep per-mesh resources (orders, index buffers) keyed by mesh, and a fresh method
// is the only way to release those of the meshes that are gone.
import type { Scene } from '../src/core/scene';
import type { GlContext } from '../src/gl/context';
import { GpuScene } from '../src/methods/gpu-scene';
import { checkGpuBudget, DEFAULT_GPU_BUDGET_BYTES, estimateGpuBytes, type GpuEstimate } from '../src/methods/gpu-budget';
import { parseMethodSpec } from '../src/methods/method-spec';
import { createMethod } from '../src/methods/registry';
import type { MethodOptions, TransparencyMethod } from '../src/methods/types';

/** The exact per-fragment method: the compare view's reference. */
export const GROUND_TRUTH = 'peel';

export class Pipeline {
  private gpuScene: GpuScene | null = null;
  private current: TransparencyMethod | null = null;
  private reference: TransparencyMethod | null = null;
  private width = 1;
  private height = 1;

  /** `budgetBytes`: scenes and methods that would need more GPU memory are refused before any upload. */
  constructor(private readonly ctx: GlContext, private methodId: string, readonly budgetBytes = DEFAULT_GPU_BUDGET_BYTES) {}

  /** The estimate the budget checks for the current scene and methods (tests compare it with what they hold). */
  estimate(): GpuEstimate | null {
    return this.gpuScene ? estimateGpuBytes(this.gpuScene.scene, this.methodsFor(this.methodId, !!this.reference)) : null;
  }

  // `id` is a method spec (`octosort:scope=scene`), parsed as the CLI and the benchmark do, so
  // the budget sees the options the method is built with.
  private methodsFor(id: string, withTruth: boolean): Array<{ id: string; options?: MethodOptions }> {
    const { id: base, options } = parseMethodSpec(id);
    return withTruth ? [{ id: base, options }, { id: GROUND_TRUTH }] : [{ id: base, options }];
  }

  get scene(): GpuScene | null {
    return this.gpuScene;
  }

  get method(): TransparencyMethod | null {
    return this.current;
  }

  /**
   * Per-mesh GPU bytes of the scene, the method and the ground truth, without the
   * size-dependent targets: what the budget's estimate counts.
   */
  get meshAndMethodBytes(): number {
    const prefix = (m: TransparencyMethod | null) => (m ? this.ctx.bytesHeld(`${m.id}:`) : 0);
    return (this.gpuScene?.byteLength ?? 0) + prefix(this.current) + prefix(this.reference);
  }

  /** GPU bytes of the method and the scene's meshes (the ground truth is not counted). */
  get byteLength(): number {
    return (this.current?.byteLength ?? 0) + (this.gpuScene?.byteLength ?? 0);
  }

  /**
   * Uploads `scene` and prepares the method for it. On failure the previous scene and method
   * stay as they were and the error is thrown.
   */
  setScene(scene: Scene): void {
    checkGpuBudget(scene, this.methodsFor(this.methodId, !!this.reference), this.budgetBytes);
    const gpu = new GpuScene(this.ctx, scene);
    let method: TransparencyMethod | null = null;
    let reference: TransparencyMethod | null = null;
    try {
      method = this.build(this.methodId, gpu);
      if (this.reference) reference = this.build(GROUND_TRUTH, gpu);
    } catch (e) {
      method?.dispose();
      gpu.dispose();
      throw e;
    }
    this.current?.dispose();
    this.reference?.dispose();
    this.gpuScene?.dispose();
    this.gpuScene = gpu;
    this.current = method;
    this.reference = reference;
  }

  /** Switches method; when the new one cannot be created the old one keeps running. */
  setMethod(id: string): void {
    if (!this.gpuScene) {
      this.methodId = id;
      return;
    }
    checkGpuBudget(this.gpuScene.scene, this.methodsFor(id, !!this.reference), this.budgetBytes);
    const method = this.build(id, this.gpuScene);
    this.current?.dispose();
    this.current = method;
    this.methodId = id;
  }

  /** The ground-truth method, created on first use (the compare view turning on). */
  groundTruth(): TransparencyMethod | null {
    if (!this.reference && this.gpuScene) {
      checkGpuBudget(this.gpuScene.scene, this.methodsFor(this.methodId, true), this.budgetBytes);
      this.reference = this.build(GROUND_TRUTH, this.gpuScene);
    }
    return this.reference;
  }

  /** The compare view is off: its method's targets are full-screen, so give them back. */
  releaseGroundTruth(): void {
    this.reference?.dispose();
    this.reference = null;
  }

  setSize(width: number, height: number): void {
    this.width = width;
    this.height = height;
    this.current?.resize(width, height);
    this.reference?.resize(width, height);
  }

  private build(id: string, gpu: GpuScene): TransparencyMethod {
    const spec = parseMethodSpec(id);
    if (spec.prepare) throw new Error(`method '${id}': prepare= is the demo's own Prepare setting, not part of the method`);
    // scope=scene: the demo builds the tree in octosort/worker and keeps drawing meanwhile.
    const options = spec.options?.scope === 'scene' && spec.options.sceneBuild === undefined ? { ...spec.options, sceneBuild: 'worker' } : spec.options;
    const m = createMethod(spec.id, this.ctx, options);
    try {
      gpu.prepare(m);
      m.resize(this.width, this.height);
    } catch (e) {
      m.dispose();
      throw e;
    }
    return m;
  }
}
