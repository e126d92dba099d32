// Shared vertex shading of the WebGPU methods, the same arithmetic as src/gl/shaders/shade.glsl
// (read it for the meaning of each mode), so images compare exactly with WebGL2:
//   shading 0 = lit, 1 = position (premultiplied base colour), 2 = count (1/255 red, alpha 0).
//
// Draw is one record per draw in a uniform buffer bound with a dynamic offset (stride 256,
// the minimum uniform offset alignment). Byte layout (draw-uniforms.ts writes it):
//     0 modelView      mat4x4f
//    64 projection     mat4x4f (WebGL depth convention; transformVertex remaps z)
//   128 windowToRay    mat3x3f, 3 columns of vec3 padded to 16 bytes (octosort's ray test)
//   176 cameraModel    vec3f
//   188 clipMarginPerW f32
//   192 alpha          f32
//   196 shading        u32
//   200 rayTest        u32
//   204 windowYOffset  f32 WebGL window y = windowYOffset + windowYScale * position.y
//   208 triangleBase   u32 (abuffer: the object's first triangle in the frame)
//   212 windowYScale   f32 +1: the target holds rows bottom up (WebGL's orientation), -1: top
//                      down (WebGPU's, for presenting); clip y is multiplied by -windowYScale
//   216 pieceMarginPerW f32 option pieceClip: the piece band (pieceClipMarginPx) in model
//                      units per clip w (piece-clip-distances.wgsl); 0 where no piece clips
//   220 skipPieceTest  u32 1: the piece test keeps every fragment (count shading with
//                      countKeepsPieceTest off, the fragment cost; never an image)
// 224 bytes in all (the struct's size, mat4's 16-byte alignment): the binding's minBindingSize.
struct Draw {
  modelView: mat4x4f,
  projection: mat4x4f,
  windowToRay: mat3x3f,
  cameraModel: vec3f,
  clipMarginPerW: f32,
  alpha: f32,
  shading: u32,
  rayTest: u32,
  windowYOffset: f32,
  triangleBase: u32,
  windowYScale: f32,
  pieceMarginPerW: f32,
  skipPieceTest: u32,
}

@group(0) @binding(0) var<uniform> draw: Draw;

fn shadeVertexPremult(p: vec3f, n: vec3f) -> vec4f {
  return shadeVertexPremultWith(p, n, draw.modelView);
}

// As shadeVertexPremult with the vertex's own model-view (octosort scope=scene: one draw holds
// many objects, each vertex picks its object's matrix; shade.glsl's shadeVertexPremultWith).
fn shadeVertexPremultWith(p: vec3f, n: vec3f, modelView: mat4x4f) -> vec4f {
  let baseColor = clamp(p * 0.5 + 0.5, vec3f(0.0), vec3f(1.0));
  if (draw.shading == 2u) {
    return vec4f(1.0 / 255.0, 0.0, 0.0, 0.0);
  }
  if (draw.shading == 1u) {
    return vec4f(baseColor * draw.alpha, draw.alpha);
  }
  let lightVector = normalize(vec4f(-1.0, 3.0, 1.0, 0.0));
  let normVector = vec4f(n, 0.0);
  let normView = normalize(modelView * normVector);
  let edgeShade = 1.0 - pow(1.0 - abs(normView.z), 2.0) * 0.7 + 0.3;
  let reflectionVector = reflect(lightVector, normVector);
  let reflectionView = normalize(modelView * reflectionVector);
  let specularLight = pow(max(0.0, -reflectionView.z), 30.0) * 0.5;
  return vec4f(min(baseColor * edgeShade, vec3f(1.0)) * draw.alpha + specularLight, draw.alpha);
}

// The projection is WebGL's (clip z in [-w, w]); WebGPU clips z to [0, w], so z is mapped
// to (z + w) / 2, which gives window depth z_ndc / 2 + 1/2 as WebGL's default depth range.
// In WebGL's orientation (windowYScale = +1) clip y is negated: the image lands in the
// texture bottom row first, as in a WebGL framebuffer, and then SwiftShader rasterises
// exactly the pixels ANGLE does for WebGL2 (measured: 0 of 65536 pixels differ for method
// none, against 5000-8000 edge pixels in WebGPU's own orientation, where a pixel centre
// on an edge falls to the other side of the fill rule).
fn transformVertex(p: vec3f) -> vec4f {
  return transformVertexWith(p, draw.modelView);
}

fn transformVertexWith(p: vec3f, modelView: mat4x4f) -> vec4f {
  let c = draw.projection * (modelView * vec4f(p, 1.0));
  return vec4f(c.x, -draw.windowYScale * c.y, 0.5 * (c.z + c.w), c.w);
}

struct VertexIn {
  @location(0) position: vec3f,
  @location(1) normal: vec3f,
}
