import type { GlContext, Restorable } from './context';

/** Fixed attribute locations shared by every program, so one vertex array serves them all. */
export const ATTRIB = { position: 0, normal: 1 } as const;

export class ShaderCompileError extends Error {
  constructor(readonly label: string, readonly stage: 'vertex' | 'fragment' | 'link', readonly log: string, source?: string) {
    super(`${label}: ${stage} ${stage === 'link' ? 'failed' : 'shader failed to compile'}:\n${annotate(log, source)}`);
    this.name = 'ShaderCompileError';
  }
}

/**
 * Drivers report errors as "ERROR: 0:LINE: message". Quote the offending source lines
 * under each message, with numbers, so an error in an assembled shader is findable.
 */
function annotate(log: string, source?: string): string {
  if (!source) return log.trim();
  const lines = source.split('\n');
  const out: string[] = [];
  for (const entry of log.trim().split('\n')) {
    out.push(entry);
    const m = /(?:ERROR|WARNING):\s*\d+:(\d+):/.exec(entry);
    if (m) {
      const n = Number(m[1]);
      for (let i = Math.max(1, n - 1); i <= Math.min(lines.length, n + 1); i++) {
        out.push(`  ${i === n ? '>' : ' '} ${String(i).padStart(4)} | ${lines[i - 1]}`);
      }
    }
  }
  return out.join('\n');
}

export interface ProgramSource {
  vertex: string;
  fragment: string;
  /** Lines inserted after `#version` (e.g. `#define CLIP_DISTANCE 1`, extension directives). */
  defines?: string[];
}

/** Puts `#version 300 es` first, then the defines, then the body (which must not repeat #version). */
export function assemble(body: string, defines: string[] = []): string {
  const stripped = body.replace(/^\s*#version[^\n]*\n/, '');
  return ['#version 300 es', ...defines, stripped].join('\n');
}

/**
 * A linked program with a uniform-location cache. Keeps its sources so it can recompile
 * after context loss.
 */
export class Program implements Restorable {
  program!: WebGLProgram;
  private locations = new Map<string, WebGLUniformLocation | null>();
  readonly byteLength = 0;

  constructor(private readonly ctx: GlContext, readonly label: string, private readonly source: ProgramSource) {
    this.build();
    ctx.track(this);
  }

  private build(): void {
    const gl = this.ctx.gl;
    const vs = this.compile(gl.VERTEX_SHADER, assemble(this.source.vertex, this.source.defines), 'vertex');
    const fs = this.compile(gl.FRAGMENT_SHADER, assemble(this.source.fragment, this.source.defines), 'fragment');
    const p = gl.createProgram();
    if (!p) throw new ShaderCompileError(this.label, 'link', 'createProgram returned null');
    gl.attachShader(p, vs);
    gl.attachShader(p, fs);
    gl.bindAttribLocation(p, ATTRIB.position, 'aPosition');
    gl.bindAttribLocation(p, ATTRIB.normal, 'aNormal');
    gl.linkProgram(p);
    gl.deleteShader(vs);
    gl.deleteShader(fs);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS) && !gl.isContextLost()) {
      const log = gl.getProgramInfoLog(p) ?? '';
      gl.deleteProgram(p);
      throw new ShaderCompileError(this.label, 'link', log);
    }
    this.program = p;
    this.locations.clear();
  }

  private compile(type: number, src: string, stage: 'vertex' | 'fragment'): WebGLShader {
    const gl = this.ctx.gl;
    const s = gl.createShader(type);
    if (!s) throw new ShaderCompileError(this.label, stage, 'createShader returned null');
    gl.shaderSource(s, src);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS) && !gl.isContextLost()) {
      const log = gl.getShaderInfoLog(s) ?? '';
      gl.deleteShader(s);
      throw new ShaderCompileError(this.label, stage, log, src);
    }
    return s;
  }

  restore(): void {
    this.build();
  }

  use(): void {
    this.ctx.gl.useProgram(this.program);
  }

  get gl(): WebGL2RenderingContext {
    return this.ctx.gl;
  }

  mat4(name: string, m: Float32Array): void {
    this.ctx.gl.uniformMatrix4fv(this.loc(name), false, m);
  }

  float(name: string, v: number): void {
    this.ctx.gl.uniform1f(this.loc(name), v);
  }

  int(name: string, v: number): void {
    this.ctx.gl.uniform1i(this.loc(name), v);
  }

  uint(name: string, v: number): void {
    this.ctx.gl.uniform1ui(this.loc(name), v);
  }

  vec3(name: string, x: number, y: number, z: number): void {
    this.ctx.gl.uniform3f(this.loc(name), x, y, z);
  }

  loc(name: string): WebGLUniformLocation | null {
    let l = this.locations.get(name);
    if (l === undefined) {
      l = this.ctx.gl.getUniformLocation(this.program, name);
      this.locations.set(name, l);
    }
    return l;
  }

  dispose(): void {
    this.ctx.gl.deleteProgram(this.program);
    this.ctx.untrack(this);
  }
}
