import { OCTOSORT_FRAGMENT_CHUNK, OCTOSORT_VERTEX_CHUNK } from '../webgl/chunks';
import { OCTOSORT_PIECE_FRAGMENT_CHUNK, OCTOSORT_PIECE_VERTEX_CHUNK } from '../webgl/pieces';
import type { OctosortFeatures } from '../webgl/features';
import pieceClipDistancesGlsl from '../gl/shaders/piece-clip-distances.glsl?raw';
import { OctosortThreeError } from './errors';

/** The shader sources three hands to `material.onBeforeCompile` (its `parameters` object). */
export interface ShaderSources {
  vertexShader: string;
  fragmentShader: string;
}

const MAIN = /\bvoid\s+main\s*\(\s*(?:void\s*)?\)/g;
export const USER_MAIN = 'octosort_userMain';
/**
 * The piece stream's edge-test attributes (a split mesh drawn raster-neutrally, see
 * OctosortMesh): the geometry's attributes of these names, vec4 each, the same on a piece's
 * three vertices.
 */
export const PIECE_EDGE_ATTRIBUTES = ['octosortPieceEdge0', 'octosortPieceEdge1', 'octosortPieceEdge2'] as const;

/** pieceClip's attribute: each edge test's gradient length in model space (core pieceEdgeScales), vec3, the same on a piece's three vertices. */
export const PIECE_EDGE_SCALE_ATTRIBUTE = 'octosortPieceEdgeScale';

/**
 * Adds octosort's GLSL chunks to a three.js material's shaders, in place, without touching
 * the material's own code: its `main` is renamed and called from a new `main` that runs
 * octosort around it (the vertex stage then calls octosortVertex(position, gl_Position) with
 * three's model-space `position` attribute, the space the orders live in; the fragment stage
 * discards first what another pass keeps). Renaming works for any shader whatever its exits
 * (an early `return` in main still reaches octosort's code), which a text patch at three's
 * `#include` points would not for ShaderMaterial and RawShaderMaterial.
 *
 * Extensions: for built-in materials and ShaderMaterial, three writes the `#extension` lines
 * itself (material.extensions.clipCullDistance / multiDraw; they must precede every
 * declaration, and three's own prefix has declarations), so only the `#define`s go in here.
 * A RawShaderMaterial has only `#define`s before its text, and `#extension` may follow
 * preprocessor lines, so there the whole prelude goes at the top.
 */
export function injectOctosort(shader: ShaderSources, features: OctosortFeatures, raw: boolean, label: string, piecesMode: 'none' | 'test' | 'clip' = 'none'): void {
  const pieces = piecesMode !== 'none';
  if (piecesMode === 'clip' && raw) throw new OctosortThreeError(`${label}: pieceClip needs three's modelViewMatrix and projectionMatrix, which a RawShaderMaterial need not declare; use pieceClip: false`);
  const defines = features.vertexPrelude.split('\n').filter((l) => l.startsWith('#define')).join('\n');
  const vertex = renameMain(shader.vertexShader, 'vertex', label);
  const fragment = renameMain(shader.fragmentShader, 'fragment', label);
  if (raw && !/\b(?:in|attribute)\s+(?:(?:highp|mediump|lowp)\s+)?vec3\s+position\s*;/.test(vertex)) {
    throw new OctosortThreeError(`${label}: the RawShaderMaterial's vertex shader declares no 'in vec3 position', the model-space position octosort clips with`);
  }
  const prelude = raw ? `${features.vertexPrelude}\n` : '';
  // Raster-neutral pieces (octosort/webgl's piece chunks): each piece is drawn as its source
  // triangle, and the fragment test keeps the piece's part; gl_VertexID % 3 is the corner,
  // which holds because the order index lists piece t as vertices 3t..3t+2.
  const [e0, e1, e2] = PIECE_EDGE_ATTRIBUTES;
  const pieceVertex = pieces ? `in vec4 ${e0};\nin vec4 ${e1};\nin vec4 ${e2};\n${OCTOSORT_PIECE_VERTEX_CHUNK}\n` : '';
  // pieceClip: the shared clip-distance function (octosort's own piece programs use it too),
  // its band per clip w from three's per-object matrices (uploaded for every draw, unlike a
  // material uniform) and octosortPieceClipPixel (per material and frame: the viewport): the
  // arithmetic of core's windowToRayMatrix margin, in the shader.
  const clipChunk = piecesMode === 'clip'
    ? `in vec3 ${PIECE_EDGE_SCALE_ATTRIBUTE};\nuniform vec2 octosortPieceClipPixel;\n${pieceClipDistancesGlsl}\n` +
      'float octosortPieceMarginPerW() {\n  mat3 l = mat3(modelViewMatrix);\n  float s = min(min(length(l[0]), length(l[1])), length(l[2]));\n' +
      '  return max(octosortPieceClipPixel.x / abs(projectionMatrix[0][0]), octosortPieceClipPixel.y / abs(projectionMatrix[1][1])) / s;\n}\n'
    : '';
  const clipCall = piecesMode === 'clip' ? `\n#ifdef OCTOSORT_CLIP_DISTANCE\n  octosortPieceClipDistances(${e0}, ${e1}, ${e2}, ${PIECE_EDGE_SCALE_ATTRIBUTE}, octosortPieceMarginPerW());\n#endif` : '';
  const pieceCall = pieces ? `\n  octosortPieceVertex(${e0}, ${e1}, ${e2});${clipCall}` : '';
  shader.vertexShader = `${prelude}${vertex}\n${raw ? '' : defines}\n${OCTOSORT_VERTEX_CHUNK}\n${pieceVertex}${clipChunk}void main() {\n  ${USER_MAIN}();\n  octosortVertex(position, gl_Position);${pieceCall}\n}\n`;
  const pieceFragment = pieces ? `${OCTOSORT_PIECE_FRAGMENT_CHUNK}\n` : '';
  const pieceTest = pieces ? '\n  if (!octosortPieceKeepsFragment()) discard;' : '';
  shader.fragmentShader = `${fragment}\n${OCTOSORT_FRAGMENT_CHUNK}\n${pieceFragment}void main() {\n  if (!octosortKeepFragment()) discard;${pieceTest}\n  ${USER_MAIN}();\n}\n`;
}

export function renameMain(source: string, stage: string, label: string): string {
  if (source.includes(USER_MAIN)) throw new OctosortThreeError(`${label}: the ${stage} shader already holds octosort's code (onBeforeCompile chained twice?)`);
  const found = source.match(MAIN)?.length ?? 0;
  if (found !== 1) throw new OctosortThreeError(`${label}: expected one 'void main()' in the material's ${stage} shader, found ${found}`);
  return source.replace(MAIN, `void ${USER_MAIN}()`);
}
