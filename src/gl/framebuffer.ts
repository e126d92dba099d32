import type { GlContext, Restorable } from './context';

export interface AttachmentSpec {
  internalFormat: number;
  format: number;
  type: number;
  /** Bytes per texel, for memory accounting. */
  bytesPerTexel: number;
  /** NEAREST everywhere: these are read 1:1 by full-screen passes. */
}

export interface TargetSpec {
  colors: AttachmentSpec[];
  /** A depth texture (DEPTH_COMPONENT32F) that a later pass can sample, or a renderbuffer. */
  depth?: 'texture' | 'renderbuffer' | null;
}

/**
 * An offscreen render target with several colour textures and optional depth. Resizing
 * deletes the old textures before creating new ones (no leak per resize); restore() rebuilds
 * at the current size after context loss.
 */
export class Framebuffer implements Restorable {
  framebuffer!: WebGLFramebuffer;
  colors: WebGLTexture[] = [];
  depthTexture: WebGLTexture | null = null;
  private depthRenderbuffer: WebGLRenderbuffer | null = null;
  width = 0;
  height = 0;

  constructor(private readonly ctx: GlContext, readonly label: string, private readonly spec: TargetSpec, width = 1, height = 1) {
    this.width = width;
    this.height = height;
    this.restore();
    ctx.track(this);
  }

  get byteLength(): number {
    const texels = this.width * this.height;
    const color = this.spec.colors.reduce((n, c) => n + c.bytesPerTexel, 0);
    return texels * (color + (this.spec.depth ? 4 : 0));
  }

  resize(width: number, height: number): void {
    if (width === this.width && height === this.height) return;
    this.release();
    this.width = width;
    this.height = height;
    this.restore();
  }

  restore(): void {
    const gl = this.ctx.gl;
    const fb = gl.createFramebuffer();
    if (!fb) throw new Error(`${this.label}: createFramebuffer failed`);
    this.framebuffer = fb;
    gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
    this.colors = this.spec.colors.map((c, i) => {
      const t = this.makeTexture(c.internalFormat, c.format, c.type);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0 + i, gl.TEXTURE_2D, t, 0);
      return t;
    });
    if (this.spec.depth === 'texture') {
      this.depthTexture = this.makeTexture(gl.DEPTH_COMPONENT32F, gl.DEPTH_COMPONENT, gl.FLOAT);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, this.depthTexture, 0);
    } else if (this.spec.depth === 'renderbuffer') {
      this.depthRenderbuffer = gl.createRenderbuffer();
      gl.bindRenderbuffer(gl.RENDERBUFFER, this.depthRenderbuffer);
      gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT32F, this.width, this.height);
      gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, this.depthRenderbuffer);
    }
    gl.drawBuffers(this.colors.map((_, i) => gl.COLOR_ATTACHMENT0 + i));
    const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    if (status !== gl.FRAMEBUFFER_COMPLETE && !gl.isContextLost()) {
      throw new Error(`${this.label}: framebuffer incomplete (status 0x${status.toString(16)})`);
    }
  }

  private makeTexture(internalFormat: number, format: number, type: number): WebGLTexture {
    const gl = this.ctx.gl;
    const t = gl.createTexture();
    if (!t) throw new Error(`${this.label}: createTexture failed`);
    gl.bindTexture(gl.TEXTURE_2D, t);
    gl.texStorage2D(gl.TEXTURE_2D, 1, internalFormat, this.width, this.height);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    gl.bindTexture(gl.TEXTURE_2D, null);
    void format;
    void type;
    return t;
  }

  private release(): void {
    const gl = this.ctx.gl;
    for (const t of this.colors) gl.deleteTexture(t);
    if (this.depthTexture) gl.deleteTexture(this.depthTexture);
    if (this.depthRenderbuffer) gl.deleteRenderbuffer(this.depthRenderbuffer);
    gl.deleteFramebuffer(this.framebuffer);
    this.colors = [];
    this.depthTexture = null;
    this.depthRenderbuffer = null;
  }

  bind(): void {
    const gl = this.ctx.gl;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
    gl.viewport(0, 0, this.width, this.height);
  }

  dispose(): void {
    this.release();
    this.ctx.untrack(this);
  }
}

/** Common attachment formats. RGBA16F needs EXT_color_buffer_float to be renderable. */
export function formats(gl: WebGL2RenderingContext) {
  return {
    rgba8: { internalFormat: gl.RGBA8, format: gl.RGBA, type: gl.UNSIGNED_BYTE, bytesPerTexel: 4 },
    rgba16f: { internalFormat: gl.RGBA16F, format: gl.RGBA, type: gl.HALF_FLOAT, bytesPerTexel: 8 },
    rgba32f: { internalFormat: gl.RGBA32F, format: gl.RGBA, type: gl.FLOAT, bytesPerTexel: 16 },
    r16f: { internalFormat: gl.R16F, format: gl.RED, type: gl.HALF_FLOAT, bytesPerTexel: 2 },
    r32f: { internalFormat: gl.R32F, format: gl.RED, type: gl.FLOAT, bytesPerTexel: 4 },
    /** Integer target (no blending, no filtering): peel's triangle index per pixel. */
    r32ui: { internalFormat: gl.R32UI, format: gl.RED_INTEGER, type: gl.UNSIGNED_INT, bytesPerTexel: 4 },
    rg32f: { internalFormat: gl.RG32F, format: gl.RG, type: gl.FLOAT, bytesPerTexel: 8 },
  } satisfies Record<string, AttachmentSpec>;
}
