// WBOIT geometry pass (McGuire & Bavoil 2013; weight from McGuire 2015). Writes two
// half-float targets, blended additively / multiplicatively by the method (wboit.ts):
//
//   layout        attachment 0 (RGBA16F)            attachment 1 (R16F)
//   indexed       rgb = sum w*C, a = sum w*alpha     r = prod (1 - alpha)   (revealage)
//   separate      rgb = sum w*C, a = prod(1-alpha)   r = sum w*alpha
//
// C is the shared shading's premultiplied colour, used as is: its rgb may exceed alpha (the
// specular term is added unpremultiplied), and the composite's division by sum w*alpha
// keeps that surplus, so highlights survive exactly as in the ordered methods.
precision highp float;

in vec4 vColor;
layout(location = 0) out vec4 outAccum;
layout(location = 1) out vec4 outSecond;

// McGuire's 2015 default weight ("Implementing Weighted, Blended Order-Independent
// Transparency", casual-effects.blogspot.com, March 2015), written for window depth
// gl_FragCoord.z in [0, 1] (the default glDepthRange):
//   w = clamp((8 min(1, a) + 0.01)^3 * 1e8 * (1 - 0.95 z)^3, 1e-2, 3e2)
// The alpha term lets nearly invisible fragments count for almost nothing; the depth term
// falls with z, so nearer surfaces dominate the average. The upper clamp, 3e2, keeps
// sum w*C inside half-float range (65504) for about 200 full-weight layers, the lower clamp
// keeps the weight from underflowing. Saturation: even at the far plane (z = 1)
// (1 - 0.95 z)^3 = 1.25e-4, so w >= (8 alpha + 0.01)^3 * 1.25e4, which reaches the 3e2 clamp
// for alpha >= 0.035. For the alphas octosort renders the weight is therefore 3e2 at every
// depth, and WBOIT reduces to a plain average of the layers' colours (coverage stays exact).
// That is the published default, not a bug; its colour error is the method's known
// limitation (report section 2.3 and figure 10), and the tests document it.
float wboitWeight(float alpha) {
    float a = min(1.0, alpha) * 8.0 + 0.01;
    float b = 1.0 - 0.95 * gl_FragCoord.z;
    return clamp(a * a * a * 1e8 * b * b * b, 1e-2, 3e2);
}

void main(void) {
    vec4 c = shadedFragment(vColor);
    float w = wboitWeight(c.a);
#if WBOIT_SEPARATE
    // One blend function for both attachments: (ONE, ONE) on rgb, (ZERO, ONE_MINUS_SRC_ALPHA)
    // on alpha. Attachment 0's alpha therefore multiplies in (1 - alpha): the revealage.
    // Attachment 1 has only a red channel, which the rgb factors (ONE, ONE) sum: w*alpha.
    outAccum = vec4(c.rgb * w, c.a);
    outSecond = vec4(c.a * w, 0.0, 0.0, 1.0);
#else
    // Per-attachment blending: attachment 0 (ONE, ONE) sums everything, attachment 1
    // (ZERO, ONE_MINUS_SRC_COLOR) multiplies its red channel by (1 - alpha).
    outAccum = c * w;
    outSecond = vec4(c.a, 0.0, 0.0, 1.0);
#endif
}
