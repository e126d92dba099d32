// Fragment stage of method `octosort` drawing a split mesh raster-neutrally: the piece test
// (src/webgl/shaders/octosort-piece-fragment.glsl) keeps the piece's part of its source
// triangle, the octant ray test (octosort-fragment.glsl) one pass per pixel.
// uSkipPieceTest 1 (count shading with countKeepsPieceTest off, never an image) keeps every
// rasterised fragment of the source triangle: the piece stream's fragment cost. Its default, 0,
// keeps the test on, so a program that never sets it (scope=scene's) draws pieces correctly.
uniform int uSkipPieceTest;
in vec4 vColor;
layout(location = 0) out vec4 outColor;

void main(void) {
    if (uSkipPieceTest == 0 && !octosortPieceKeepsFragment()) discard;
    if (!octosortKeepFragment()) discard;
    outColor = shadedFragment(vColor);
}
