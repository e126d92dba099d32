// Option pieceClip on WebGPU (octosort-piece.wgsl and octosort-scene.wgsl): the three clip
// distances of a piece's edge tests at one corner of its source, the WGSL twin of
// src/gl/shaders/piece-clip-distances.glsl (read it for why this is exact). Each test
// a u + b v + c at this corner's reference coordinates r ((0,0), (1,0), (0,1) at A, B, C),
// pushed outwards by the band: draw.pieceMarginPerW (pieceClipMarginPx in model units per clip
// w, windowToRayMatrix's margin, core ray-matrix.ts) x clip w x |gradient| (core
// piece-edge-scales.ts, per edge). Affine over the source like the test, so the rasteriser's
// clipped polygon holds the piece and a band around its internal edges; the exact piece test
// (piece-edge.wgsl) decides every fragment there. A source-boundary or "always keep" test
// (0, 0, 1) with scale 0 gives 1 on every corner: never clipped.
fn pieceClipDistances(e0: vec4f, e1: vec4f, e2: vec4f, scale: vec3f, r: vec2f, clipW: f32) -> vec3f {
  let m = draw.pieceMarginPerW * clipW;
  return vec3f(dot(e0.xy, r) + e0.z, dot(e1.xy, r) + e1.z, dot(e2.xy, r) + e2.z) + scale * m;
}
