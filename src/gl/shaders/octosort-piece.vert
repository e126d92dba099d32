// Vertex stage of method `octosort` drawing a split mesh raster-neutrally: octosort.vert plus
// the public piece chunk of octosort/webgl (src/webgl/shaders/octosort-piece-vertex.glsl).
// The vertex buffer is interleavePieceVertices' (src/webgl/pieces.ts): each piece's three
// vertices are its source triangle's corners, with the piece's edge tests at locations 2-4.
// Assembled in piece-mesh.ts: prelude, shade.glsl, both chunks, this file.
layout(location = 2) in vec4 aPieceEdge0;
layout(location = 3) in vec4 aPieceEdge1;
layout(location = 4) in vec4 aPieceEdge2;
// Option pieceClip (octosort.ts): per piece edge, |gradient| in model space (piece-mesh.ts'
// pieceEdgeScales), and the on-screen margin in model units per clip w.
layout(location = 5) in vec3 aPieceEdgeScale;
uniform float uPieceMarginPerW;
out vec4 vColor;

#ifdef OCTOSORT_CLIP_DISTANCE
// Clip distances 3..5: each piece edge test at this corner, pushed outwards by the margin
// (in the test's units: model length x |gradient|). Affine over the source like the test, so
// the clipped polygon holds the piece and a band of clipMarginPx around its internal edges;
// the exact test in the fragment stage decides there. Ignored unless the method enables
// CLIP_DISTANCE3..5 (pieceClip on); a source-boundary test (0, 0, 1) is never clipped.
void pieceClipDistances(void) {
    int corner = gl_VertexID % 3;
    vec2 ref = vec2(corner == 1 ? 1.0 : 0.0, corner == 2 ? 1.0 : 0.0);
    float m = uPieceMarginPerW * gl_Position.w;
    gl_ClipDistance[3] = dot(aPieceEdge0.xy, ref) + aPieceEdge0.z + aPieceEdgeScale.x * m;
    gl_ClipDistance[4] = dot(aPieceEdge1.xy, ref) + aPieceEdge1.z + aPieceEdgeScale.y * m;
    gl_ClipDistance[5] = dot(aPieceEdge2.xy, ref) + aPieceEdge2.z + aPieceEdgeScale.z * m;
}
#endif

void main(void) {
    vColor = shadeVertexPremult();
    gl_Position = transformVertex();
    octosortVertex(aPosition, gl_Position);
    octosortPieceVertex(aPieceEdge0, aPieceEdge1, aPieceEdge2);
#ifdef OCTOSORT_CLIP_DISTANCE
    pieceClipDistances();
#endif
}
