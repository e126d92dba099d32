// Fragment stage of method `octosort`: the public fragment chunk of octosort/webgl
// (src/webgl/shaders/octosort-fragment.glsl, assembled before this file in octosort.ts)
// keeps each pixel in exactly one pass.
in vec4 vColor;
layout(location = 0) out vec4 outColor;

void main(void) {
    if (!octosortKeepFragment()) discard;
    outColor = vColor;
}
