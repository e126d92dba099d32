// A WebGL2 stand-in for Node, just enough for OctosortDrawer's buffer work: buffers are real
// ArrayBuffers (what the "GPU" holds), bufferData/bufferSubData copy into them, bindings are
// tracked per vertex array as WebGL does (ELEMENT_ARRAY_BUFFER is vertex-array state). With
// `keepContents: false` the buffers only count bytes (measuring a 5M-triangle upload without a
// second copy in the process). Draw calls are recorded, not rasterised.

export interface MockBuffer {
  size: number;
  data: Uint8Array | null;
  deleted: boolean;
}

export interface MockGlOptions {
  readonly keepContents?: boolean;
  readonly multiDraw?: boolean;
}

export class MockGl {
  readonly ARRAY_BUFFER = 0x8892;
  readonly ELEMENT_ARRAY_BUFFER = 0x8893;
  readonly ELEMENT_ARRAY_BUFFER_BINDING = 0x8895;
  readonly VERTEX_ARRAY_BINDING = 0x85b5;
  readonly CURRENT_PROGRAM = 0x8b8d;
  readonly STATIC_DRAW = 0x88e4;
  readonly UNSIGNED_SHORT = 0x1403;
  readonly UNSIGNED_INT = 0x1405;
  readonly TRIANGLES = 0x0004;

  readonly buffers: MockBuffer[] = [];
  /** bufferSubData calls: bytes written each time (the upload's chunking). */
  readonly writes: number[] = [];
  readonly draws: Array<{ count: number; type: number; offset: number }> = [];
  program: object | null = { program: true };
  private vao: object | null = null;
  private readonly elementsOf = new Map<object | null, MockBuffer | null>();
  private contextLost = false;

  constructor(private readonly options: MockGlOptions = {}) {}

  get asWebGl(): WebGL2RenderingContext {
    return this as unknown as WebGL2RenderingContext;
  }

  getExtension(name: string): unknown {
    if (name === 'WEBGL_multi_draw' && this.options.multiDraw) {
      return { multiDrawElementsWEBGL: (_m: number, counts: Int32Array, _c: number, type: number, offsets: Int32Array, _o: number, n: number) => {
        for (let i = 0; i < n; i++) this.draws.push({ count: counts[i], type, offset: offsets[i] });
      } };
    }
    return null;
  }
  getParameter(p: number): unknown {
    if (p === this.ELEMENT_ARRAY_BUFFER_BINDING) return this.elementsOf.get(this.vao) ?? null;
    if (p === this.VERTEX_ARRAY_BINDING) return this.vao;
    if (p === this.CURRENT_PROGRAM) return this.program;
    return 0;
  }
  isContextLost(): boolean {
    return this.contextLost;
  }
  /** As WEBGL_lose_context: every object of the context is gone. */
  loseContext(): void {
    this.contextLost = true;
    for (const b of this.buffers) this.deleteBuffer(b);
  }
  restoreContext(): void {
    this.contextLost = false;
  }
  createBuffer(): MockBuffer | null {
    if (this.contextLost) return null;
    const b: MockBuffer = { size: 0, data: null, deleted: false };
    this.buffers.push(b);
    return b;
  }
  deleteBuffer(b: MockBuffer): void {
    b.deleted = true;
    b.data = null;
  }
  bindVertexArray(v: object | null): void {
    this.vao = v;
  }
  bindBuffer(target: number, b: MockBuffer | null): void {
    if (target === this.ELEMENT_ARRAY_BUFFER) this.elementsOf.set(this.vao, b);
  }
  private bound(target: number): MockBuffer {
    const b = target === this.ELEMENT_ARRAY_BUFFER ? this.elementsOf.get(this.vao) : null;
    if (!b) throw new Error('mock GL: no buffer bound');
    return b;
  }
  bufferData(target: number, size: number, _usage: number): void {
    const b = this.bound(target);
    b.size = size;
    b.data = this.options.keepContents === false ? null : new Uint8Array(size);
  }
  bufferSubData(target: number, offset: number, src: ArrayBufferView): void {
    const b = this.bound(target);
    if (offset + src.byteLength > b.size) throw new Error(`mock GL: bufferSubData of ${src.byteLength} bytes at ${offset} overflows ${b.size}`);
    b.data?.set(new Uint8Array(src.buffer, src.byteOffset, src.byteLength), offset);
    this.writes.push(src.byteLength);
  }
  drawElements(_mode: number, count: number, type: number, offset: number): void {
    this.draws.push({ count, type, offset });
  }
  getUniformLocation(): null {
    return null;
  }
  uniform1i(): void {}
}
