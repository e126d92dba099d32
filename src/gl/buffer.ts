import type { GlContext, Restorable } from './context';

export type BufferKind = 'vertex' | 'index';

/**
 * A GL buffer that keeps its CPU data so it can be rebuilt after context loss.
 * Index buffers are bound with the vertex array unbound first: ELEMENT_ARRAY_BUFFER is
 * vertex-array state, and binding it while some method's VAO is bound would silently
 * rewire that VAO.
 */
export class GpuBuffer implements Restorable {
  buffer!: WebGLBuffer;
  private data: ArrayBufferView;

  constructor(
    private readonly ctx: GlContext,
    readonly label: string,
    readonly kind: BufferKind,
    data: ArrayBufferView,
    private readonly usage: 'static' | 'dynamic' = 'static',
  ) {
    this.data = data;
    this.restore();
    ctx.track(this);
  }

  get byteLength(): number {
    return this.data.byteLength;
  }

  private get target(): number {
    const gl = this.ctx.gl;
    return this.kind === 'vertex' ? gl.ARRAY_BUFFER : gl.ELEMENT_ARRAY_BUFFER;
  }

  restore(): void {
    const gl = this.ctx.gl;
    const b = gl.createBuffer();
    if (!b) throw new Error(`${this.label}: createBuffer failed`);
    this.buffer = b;
    gl.bindVertexArray(null);
    gl.bindBuffer(this.target, b);
    gl.bufferData(this.target, this.data, this.usage === 'static' ? gl.STATIC_DRAW : gl.DYNAMIC_DRAW);
    gl.bindBuffer(this.target, null);
  }

  /**
   * Replaces the contents (same size: no reallocation). `data` is retained for restore, so
   * callers that reuse one typed array per frame pay no copy here.
   */
  update(data: ArrayBufferView): void {
    if (data.byteLength !== this.data.byteLength) throw new Error(`${this.label}: update size ${data.byteLength} != ${this.data.byteLength}`);
    this.data = data;
    const gl = this.ctx.gl;
    gl.bindVertexArray(null);
    gl.bindBuffer(this.target, this.buffer);
    gl.bufferSubData(this.target, 0, data);
    gl.bindBuffer(this.target, null);
  }

  /**
   * Replaces `data.byteLength` bytes from `byteOffset` (octosort's outside order slots), in
   * the GL buffer and in the retained copy that restore() re-uploads after context loss.
   */
  updateRange(byteOffset: number, data: ArrayBufferView): void {
    if (byteOffset < 0 || byteOffset + data.byteLength > this.data.byteLength) {
      throw new Error(`${this.label}: update of ${data.byteLength} bytes at ${byteOffset} outside ${this.data.byteLength}`);
    }
    new Uint8Array(this.data.buffer, this.data.byteOffset + byteOffset, data.byteLength).set(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    const gl = this.ctx.gl;
    gl.bindVertexArray(null);
    gl.bindBuffer(this.target, this.buffer);
    gl.bufferSubData(this.target, byteOffset, data);
    gl.bindBuffer(this.target, null);
  }

  dispose(): void {
    this.ctx.gl.deleteBuffer(this.buffer);
    this.ctx.untrack(this);
  }
}
