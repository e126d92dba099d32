// Vertex stage of both peeling methods (peel, dualpeel): the shared shading, nothing else.
// Peeling compares a fragment's depth with the depth the *same* fragment produced in an
// earlier pass, with ==, < and >, never with a tolerance. `invariant` makes the compiler
// compute gl_Position (hence gl_FragCoord.z) bit-identically in every pass; each method also
// uses one program for all of its geometry passes, so the same code runs every time.
invariant gl_Position;
out vec4 vColor;

#ifdef KEEP_TIES
// peel's tie breaker for fragments at equal depth: the triangle's index in the frame, i.e.
// its object's first triangle (uTriangleBase, objects in draw order) plus its index in the
// mesh. Valid because peel draws triangle soups (src/methods/triangle-soup.ts): three
// vertices per triangle, so gl_VertexID / 3 is the triangle. flat: all three agree anyway.
uniform highp uint uTriangleBase;
flat out highp uint vTriangle;
#endif

void main(void) {
    vColor = shadeVertexPremult();
#ifdef KEEP_TIES
    vTriangle = uTriangleBase + uint(gl_VertexID) / 3u;
#endif
    gl_Position = transformVertex();
}
