// Fragment stage of octosort:scope=scene's plain cells drawn raster-neutrally
// (src/methods/octosort-scene.ts): the piece test of octosort/webgl
// (src/webgl/shaders/octosort-piece-fragment.glsl) keeps the piece's part of its source
// triangle; no ray test (a plain cell is one range of one order). Clipped cells use
// octosort-piece.frag (piece test and ray test). uSkipPieceTest as there (count shading with
// countKeepsPieceTest off: the fragment cost).
uniform int uSkipPieceTest;
in vec4 vColor;
layout(location = 0) out vec4 outColor;

void main(void) {
    if (uSkipPieceTest == 0 && !octosortPieceKeepsFragment()) discard;
    outColor = shadedFragment(vColor);
}
