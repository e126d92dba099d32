// Vertex stage of method `octosort` drawing a split mesh raster-neutrally: octosort.vert plus
// the public piece chunk of octosort/webgl (src/webgl/shaders/octosort-piece-vertex.glsl).
// The vertex buffer is interleavePieceVertices' (src/webgl/pieces.ts): each piece's three
// vertices are its source triangle's corners, with the piece's edge tests at locations 2-4.
// Assembled in piece-mesh.ts: prelude, shade.glsl, both chunks, piece-clip-distances.glsl, this file.
layout(location = 2) in vec4 aPieceEdge0;
layout(location = 3) in vec4 aPieceEdge1;
layout(location = 4) in vec4 aPieceEdge2;
// Option pieceClip (octosort.ts): per piece edge, |gradient| in model space (core
// piece-edge-scales.ts), and the on-screen margin in model units per clip w.
layout(location = 5) in vec3 aPieceEdgeScale;
uniform float uPieceMarginPerW;
out vec4 vColor;

void main(void) {
    vColor = shadeVertexPremult();
    gl_Position = transformVertex();
    octosortVertex(aPosition, gl_Position);
    octosortPieceVertex(aPieceEdge0, aPieceEdge1, aPieceEdge2);
#ifdef OCTOSORT_CLIP_DISTANCE
    octosortPieceClipDistances(aPieceEdge0, aPieceEdge1, aPieceEdge2, aPieceEdgeScale, uPieceMarginPerW);
#endif
}
