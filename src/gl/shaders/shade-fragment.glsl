// Shared fragment shading, included by every method's fragment shader before its own body:
// the colour a fragment contributes, identical in every method.
//
// Why a clamp: an RGBA8 target (none, sort, mcfo, octosort, the canvas) clamps each fragment's
// output to [0, 1] before blending; a float target (peel's layers, dualpeel's and wboit's
// accumulations) does not. Lit shading adds its specular term unpremultiplied, so on
// highlights rgb exceeds 1, and without this the float-target methods blended brighter
// highlights than the others (0.29% of covered pixels over 2/255 on a lit character, none of
// it ordering). Clamped per FRAGMENT, as the fixed-point targets do (clamping the vertex
// colours instead would change the interpolated values). The CPU reference clamps the same
// way (src/core/reference/fragments.ts).
precision highp float;

vec4 shadedFragment(vec4 vertexColor) {
    return clamp(vertexColor, 0.0, 1.0);
}
