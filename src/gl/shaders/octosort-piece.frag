// Fragment stage of method `octosort` drawing a split mesh raster-neutrally: the piece test
// (src/webgl/shaders/octosort-piece-fragment.glsl) keeps the piece's part of its source
// triangle, the octant ray test (octosort-fragment.glsl) one pass per pixel.
// uPieceTest 0 (count shading with countKeepsPieceTest off, never an image) keeps every
// rasterised fragment of the source triangle: the piece stream's fragment cost.
uniform int uPieceTest;
in vec4 vColor;
layout(location = 0) out vec4 outColor;

void main(void) {
    if (uPieceTest != 0 && !octosortPieceKeepsFragment()) discard;
    if (!octosortKeepFragment()) discard;
    outColor = shadedFragment(vColor);
}
