precision highp float;

// Dual depth peeling (Bavoil & Myers 2008), premultiplied colour. One program for the
// initial pass (uInit = 1) and every peel pass, so depths are bit-identical across passes.
//
// All three targets blend with MAX (one blend equation for every draw buffer: no
// OES_draw_buffers_indexed needed), so every output must be "neutral unless chosen":
//   0 outDepth  RG32F   (-near, far) of the fragments still unpeeled. MAX over (-z, z) gives
//                       (-min z, max z) in one target; (-1, -1) is neutral (cleared so).
//   1 outFront  RGBA32F front accumulation, front-to-back "under". Every fragment passes the
//                       previous value through; the one at `near` writes prev + (1 - prev.a)
//                       * colour, which is >= prev in every channel, so MAX keeps it.
//   2 outBack   RGBA16F this pass's back layer alone (0 elsewhere, cleared to 0); a
//                       full-screen pass then blends it over the back accumulation.
//
// Pitfalls handled: a fragment whose depth is both near and far (the last, middle layer)
// goes to the front only; fragments outside [near, far] were peeled already (an empty
// pixel has near = 1 > far = -1, so everything there is outside); no fragment discards,
// because the front pass-through must be written wherever geometry covers the pixel.
// Coplanar ties (two fragments with equal depth) are one layer: both compute the same
// candidate from the same previous value and MAX keeps one, as in `peel`.

uniform highp sampler2D uDepth;
uniform highp sampler2D uFront;
uniform int uInit;

in vec4 vColor;
layout(location = 0) out vec2 outDepth;
layout(location = 1) out vec4 outFront;
layout(location = 2) out vec4 outBack;

void main(void) {
    float z = gl_FragCoord.z;
    outBack = vec4(0.0);
    if (uInit == 1) {
        outDepth = vec2(-z, z);
        outFront = vec4(0.0);
        return;
    }
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec2 minMax = texelFetch(uDepth, p, 0).rg;
    vec4 front = texelFetch(uFront, p, 0);
    float near = -minMax.r;
    float far = minMax.g;
    outDepth = vec2(-1.0);
    outFront = front;
    if (z < near || z > far) return;
    if (z > near && z < far) {
        outDepth = vec2(-z, z);
        return;
    }
    if (z == near) {
        outFront = front + (1.0 - front.a) * shadedFragment(vColor);
    } else {
        outBack = shadedFragment(vColor);
    }
}
