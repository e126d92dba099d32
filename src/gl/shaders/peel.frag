precision highp float;

// Front-to-back depth peeling, one layer per pass (Everitt 2001).
//
// uPrevDepth is the depth buffer of the previous layer pass (DEPTH_COMPONENT32F, sampled as
// a plain float texture: no compare mode, NEAREST). A fragment survives only if it lies
// behind the previous layer at its pixel; the depth test then keeps the nearest survivor,
// which is the next layer.
//
// gl_FragDepth is written explicitly as gl_FragCoord.z so that the value stored in the 32-bit
// float depth buffer is, bit for bit, the value this shader compares against in the next
// pass (a driver may otherwise store its own rasterised depth). The cost, no early depth
// test, does not matter for the ground truth.
//
// Fragments at exactly equal float32 depth on one pixel (coplanar overlaps, and the two
// sheets of a surface where it folds at its silhouette) are ordered by the key
// (depth ascending, triangle index descending), so each is its own layer:
//   KEEP_TIES (default): a fragment survives if it is behind the previous layer, or at its
//     depth with a smaller triangle index (uPrevTriangle, the previous layer's R32UI
//     attachment). The depth test is LEQUAL, and fragments reach it in primitive order, so
//     of the survivors at the nearest depth the last drawn (largest index) wins. Largest
//     first, front to back, means the triangle submitted later lies on top, which is what
//     blending in submission order (and the CPU reference's stable sort) does with a tie.
//   otherwise (ties=merge, the classic algorithm): depth test LESS keeps the first one drawn
//     and the next pass discards the rest (depth <= previous): they count once.

uniform highp sampler2D uPrevDepth;
uniform int uFirstLayer;

in vec4 vColor;
layout(location = 0) out vec4 outColor;

#ifdef KEEP_TIES
uniform highp usampler2D uPrevTriangle;
flat in highp uint vTriangle;
layout(location = 1) out highp uint outTriangle;
#endif

void main(void) {
    if (uFirstLayer == 0) {
        ivec2 pixel = ivec2(gl_FragCoord.xy);
        float prev = texelFetch(uPrevDepth, pixel, 0).r;
#ifdef KEEP_TIES
        if (gl_FragCoord.z < prev) discard;
        if (gl_FragCoord.z == prev && vTriangle >= texelFetch(uPrevTriangle, pixel, 0).r) discard;
#else
        if (gl_FragCoord.z <= prev) discard;
#endif
    }
    gl_FragDepth = gl_FragCoord.z;
    outColor = shadedFragment(vColor);
#ifdef KEEP_TIES
    outTriangle = vTriangle;
#endif
}
