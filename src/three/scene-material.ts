import { GLSL3, ShaderMaterial, type Material, type WebGLProgramParametersWithUniforms, type WebGLRenderer } from 'three';
import { OCTOSORT_FRAGMENT_CHUNK, OCTOSORT_VERTEX_CHUNK } from '../webgl/chunks';
import { OCTOSORT_PIECE_FRAGMENT_CHUNK, OCTOSORT_PIECE_VERTEX_CHUNK } from '../webgl/pieces';
import type { OctosortFeatureOptions, OctosortFeatures } from '../webgl/features';
import { OctosortThreeError } from './errors';
import { renameMain, USER_MAIN } from './shader-inject';
import pieceClipDistancesGlsl from '../gl/shaders/piece-clip-distances.glsl?raw';
import preludeVert from './shaders/scene-prelude.vert.glsl?raw';
import preludeFrag from './shaders/scene-prelude.frag.glsl?raw';
import basicVert from './shaders/scene-basic.vert.glsl?raw';
import basicFrag from './shaders/scene-basic.frag.glsl?raw';

/** The per-mesh uniforms a scene material reads (see shaders/scene-prelude.*.glsl). */
export interface SceneUniforms {
  readonly octosortModelView: { value: Float32Array };
  readonly octosortColor: { value: Float32Array };
}

export function sceneUniforms(objects: number): SceneUniforms {
  return { octosortModelView: { value: new Float32Array(16 * objects) }, octosortColor: { value: new Float32Array(4 * objects) } };
}

/**
 * The default material of a scene: one ShaderMaterial (GLSL3) for all meshes, each mesh's
 * material.color and opacity read per fragment by the vertex's object id. Blending, depth and
 * side are the first mesh's (OctosortScene checks that all meshes agree on them).
 */
export function basicSceneMaterial(like: Material): ShaderMaterial {
  return new ShaderMaterial({
    name: 'octosort scene (basic)',
    glslVersion: GLSL3,
    vertexShader: basicVert,
    fragmentShader: basicFrag,
    transparent: like.transparent,
    blending: like.blending,
    premultipliedAlpha: like.premultipliedAlpha,
    depthTest: like.depthTest,
    depthWrite: like.depthWrite,
    side: like.side,
    // three would draw a DoubleSide material twice (back faces, then front faces); the orders order both.
    forceSinglePass: true,
  });
}

/** How a scene material draws the cut pieces: 'none' (raster 'retess'), 'test' (the piece test), 'clip' (the test and pieceClip's clip distances). */
export type ScenePieces = 'none' | 'test' | 'clip';

/**
 * Makes a ShaderMaterial (GLSL3) a scene material: the prelude's attributes, uniforms and
 * helpers go before its code, and its `main` is wrapped (renamed, as material-patch.ts does
 * for meshes) in one that sets the object id for the fragment stage, runs it, and then calls
 * octosortVertex with the WORLD position (the scene's orders and clip planes are in world
 * space). The uniforms object is shared with the OctosortScene, which fills it every frame.
 *
 * With `pieces` (raster 'neutral') the piece chunks of octosort/webgl go in the same way, as
 * the method octosort:scope=scene adds them: the vertex main ends with octosortPieceVertex on
 * the prelude's edge-test attributes, and the fragment main discards what the piece test
 * rejects before the material's code runs. The material's own shaders need nothing for it.
 */
export function makeSceneMaterial(m: ShaderMaterial, uniforms: SceneUniforms, objects: number, piecesMode: ScenePieces, features: (r: WebGLRenderer) => OctosortFeatures, options: OctosortFeatureOptions, label: string): void {
  const pieces = piecesMode !== 'none', clip = piecesMode === 'clip';
  const x = m as ShaderMaterial & { isRawShaderMaterial?: boolean };
  if (!(m as { isShaderMaterial?: boolean }).isShaderMaterial || x.isRawShaderMaterial) throw new OctosortThreeError(`${label}: the scene's material must be a THREE.ShaderMaterial (three's prefix declares position, projectionMatrix and the output)`);
  if (m.glslVersion !== GLSL3) throw new OctosortThreeError(`${label}: the scene's ShaderMaterial needs glslVersion: THREE.GLSL3 (octosort's chunks are GLSL ES 3.00)`);
  Object.assign(m.uniforms, uniforms);
  m.defines = { ...m.defines, OCTOSORT_OBJECTS: objects, ...(pieces ? { OCTOSORT_SCENE_PIECES: 1 } : {}) };
  const own = m.onBeforeCompile;
  m.onBeforeCompile = function (this: Material, shader: WebGLProgramParametersWithUniforms, renderer: WebGLRenderer) {
    own.call(this, shader, renderer);
    const defines = features(renderer).vertexPrelude.split('\n').filter((l) => l.startsWith('#define')).join('\n');
    const vertex = renameMain(shader.vertexShader, 'vertex', label);
    const fragment = renameMain(shader.fragmentShader, 'fragment', label);
    const pieceVertex = pieces ? `${OCTOSORT_PIECE_VERTEX_CHUNK}\n` : '';
    // pieceClip: the shared clip-distance function of octosort's own scene.vert, after the
    // piece chunk; SceneDrawer enables CLIP_DISTANCE3..5 and sets uPieceMarginPerW on the
    // program in use (three's), which three does not know about and so never overwrites.
    const clipChunk = clip ? `in vec3 octosortPieceEdgeScale;\nuniform float uPieceMarginPerW;\n${pieceClipDistancesGlsl}\n` : '';
    const clipCall = clip ? '#ifdef OCTOSORT_CLIP_DISTANCE\n  octosortPieceClipDistances(octosortPieceEdge0, octosortPieceEdge1, octosortPieceEdge2, octosortPieceEdgeScale, uPieceMarginPerW);\n#endif\n' : '';
    const pieceCall = pieces ? `  octosortPieceVertex(octosortPieceEdge0, octosortPieceEdge1, octosortPieceEdge2);\n${clipCall}` : '';
    const pieceFragment = pieces ? `${OCTOSORT_PIECE_FRAGMENT_CHUNK}\n` : '';
    const pieceTest = pieces ? '  if (!octosortPieceKeepsFragment()) discard;\n' : '';
    shader.vertexShader = `${defines}\n${preludeVert}\n${vertex}\n${OCTOSORT_VERTEX_CHUNK}\n${pieceVertex}${clipChunk}void main() {\n  octosortObjectId = octosortObjectIndex();\n  ${USER_MAIN}();\n  octosortVertex(octosortWorld, gl_Position);\n${pieceCall}}\n`;
    shader.fragmentShader = `${preludeFrag}\n${fragment}\n${OCTOSORT_FRAGMENT_CHUNK}\n${pieceFragment}void main() {\n  if (!octosortKeepFragment()) discard;\n${pieceTest}  ${USER_MAIN}();\n}\n`;
  };
  const key = m.customProgramCacheKey;
  m.customProgramCacheKey = function (this: Material) {
    return `${key.call(this)}|octosort-scene:${objects}:${piecesMode}:${options.clip ?? 'auto'}:${options.multiDraw ?? 'auto'}`;
  };
  m.extensions = { ...m.extensions, clipCullDistance: options.clip !== 'discard', multiDraw: options.multiDraw !== 'off' };
  m.needsUpdate = true;
}
