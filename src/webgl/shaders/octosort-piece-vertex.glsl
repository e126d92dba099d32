// octosort's raster-neutral piece chunk, vertex side (octosort/webgl): for a mesh split by
// preprocessing (prepareMesh), drawn so that its coverage is the UNSPLIT mesh's exactly. Each
// piece is drawn as its source triangle (the very same three vertices, so the rasteriser snaps
// and covers exactly what it covers unsplit) at the piece's place in the order; the fragment
// chunk discards what lies outside the piece. Include it in the vertex shader and call
//   octosortPieceVertex(aPieceEdge0, aPieceEdge1, aPieceEdge2);
// with the piece's three edge tests (core `rasterNeutralGeometry().planes`, 12 floats per
// piece, given to each of its 3 vertices; `interleavePieceVertices` lays them out).
//
// Reference coordinates: a point of the source A + u (B - A) + v (C - A) has (u, v), which is
// (0,0), (1,0), (0,1) at A, B, C. Piece t's vertices are 3t, 3t + 1, 3t + 2 (the source's
// corners A, B, C), and with indexed drawing gl_VertexID is the index, so corner = id mod 3:
// no attribute needed. Every piece of one source interpolates the same (u, v) at a pixel (same
// triangle, same corner values, same clipping within a pass), which is what makes the cut
// exact: the pieces' edge tests partition the source's fragments.
//
// Varyings (read by the fragment chunk): vec2 octosort_vPieceRef, flat vec4
// octosort_vPieceEdge0..2.
out vec2 octosort_vPieceRef;
flat out vec4 octosort_vPieceEdge0;
flat out vec4 octosort_vPieceEdge1;
flat out vec4 octosort_vPieceEdge2;

void octosortPieceVertex(vec4 edge0, vec4 edge1, vec4 edge2) {
    int corner = gl_VertexID % 3;
    octosort_vPieceRef = vec2(corner == 1 ? 1.0 : 0.0, corner == 2 ? 1.0 : 0.0);
    octosort_vPieceEdge0 = edge0;
    octosort_vPieceEdge1 = edge1;
    octosort_vPieceEdge2 = edge2;
}
