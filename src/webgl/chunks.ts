import vertexChunk from './shaders/octosort-vertex.glsl?raw';
import fragmentChunk from './shaders/octosort-fragment.glsl?raw';

/**
 * The GLSL ES 3.00 chunk for the app's vertex shader: declares the octosort uniforms and
 * `void octosortVertex(vec3 modelPosition, vec4 clipPosition)`, to call after gl_Position is
 * set. Needs `OctosortFeatures.vertexPrelude` right after `#version 300 es`.
 */
export const OCTOSORT_VERTEX_CHUNK: string = vertexChunk;

/**
 * The GLSL ES 3.00 chunk for the app's fragment shader: declares `bool octosortKeepFragment()`;
 * start main() with `if (!octosortKeepFragment()) discard;`.
 */
export const OCTOSORT_FRAGMENT_CHUNK: string = fragmentChunk;

/** The uniform names the chunks declare and OctosortDrawer.draw sets (see the chunks' comments). */
export const OCTOSORT_UNIFORMS = {
  cameraModel: 'octosort_cameraModel',
  clipMarginPerW: 'octosort_clipMarginPerW',
  octants: 'octosort_octants',
  windowToRay: 'octosort_windowToRay',
  rayTest: 'octosort_rayTest',
} as const;
