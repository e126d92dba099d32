import { OCTOSORT_FRAGMENT_CHUNK, OCTOSORT_VERTEX_CHUNK } from 'octosort/webgl';

// The app's own shaders: colour by model-space position, premultiplied by alpha (drawn with
// blendFunc(ONE, ONE_MINUS_SRC_ALPHA)). octosort adds two calls, marked below.
export function vertexShader(prelude: string): string {
  return `#version 300 es
${prelude}
${OCTOSORT_VERTEX_CHUNK}
layout(location = 0) in vec3 aPosition;
uniform mat4 uModelView;
uniform mat4 uProjection;
uniform float uAlpha;
out vec4 vColor;
void main() {
  vColor = vec4(clamp(aPosition * 0.5 + 0.5, 0.0, 1.0) * uAlpha, uAlpha);
  gl_Position = uProjection * (uModelView * vec4(aPosition, 1.0));
  octosortVertex(aPosition, gl_Position); // octosort: clip to the pass's octant
}`;
}

export const FRAGMENT_SHADER = `#version 300 es
precision highp float;
precision highp int;
${OCTOSORT_FRAGMENT_CHUNK}
in vec4 vColor;
out vec4 outColor;
void main() {
  if (!octosortKeepFragment()) discard; // octosort: each pixel in exactly one pass
  outColor = vColor;
}`;

/** Compiles and links, throwing the driver's log (a shader error should never pass silently). */
export function linkProgram(gl: WebGL2RenderingContext, vertexSource: string, fragmentSource: string): WebGLProgram {
  const program = gl.createProgram()!;
  for (const [type, source] of [[gl.VERTEX_SHADER, vertexSource], [gl.FRAGMENT_SHADER, fragmentSource]] as const) {
    const shader = gl.createShader(type)!;
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(`shader: ${gl.getShaderInfoLog(shader)}`);
    gl.attachShader(program, shader);
  }
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(`link: ${gl.getProgramInfoLog(program)}`);
  return program;
}
