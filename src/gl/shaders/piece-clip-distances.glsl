// Option pieceClip (methods octosort and scope=scene): clip distances 3..5 from a piece's edge
// tests, one implementation for octosort-piece.vert and scene.vert. Each test at this corner
// (gl_VertexID mod 3: the piece stream's corner rule), pushed outwards by the margin in the
// test's own units (length per clip w x |gradient|, core piece-edge-scales.ts). Affine over the
// source like the test, so the clipped polygon holds the piece and a band of pieceClipMarginPx
// around its internal edges; the exact test in the fragment stage decides there. Ignored
// unless the drawer enables CLIP_DISTANCE3..5; a source-boundary or "always keep" test
// (0, 0, 1) gives 1 on every corner: never clipped. 6 of the 8 clip distances WebGL
// guarantees (0..2: the octant planes).
#ifdef OCTOSORT_CLIP_DISTANCE
void octosortPieceClipDistances(vec4 e0, vec4 e1, vec4 e2, vec3 scale, float marginPerW) {
    int corner = gl_VertexID % 3;
    vec2 ref = vec2(corner == 1 ? 1.0 : 0.0, corner == 2 ? 1.0 : 0.0);
    float m = marginPerW * gl_Position.w;
    gl_ClipDistance[3] = dot(e0.xy, ref) + e0.z + scale.x * m;
    gl_ClipDistance[4] = dot(e1.xy, ref) + e1.z + scale.y * m;
    gl_ClipDistance[5] = dot(e2.xy, ref) + e2.z + scale.z * m;
}
#endif
