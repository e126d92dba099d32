// Method octosort on WebGPU, appended to shade.wgsl: the same clipping and ray test as
// src/gl/shaders/octosort.vert and octosort.frag (read those for why each works).
//
// The pass's octant is the draw's instance index: every pass is drawIndexed(count, 1,
// first, 0, octant), so firstInstance carries it (WebGPU has no gl_DrawID; one instance, so
// the index is exactly firstInstance).
//
// Lines marked //#clip are kept only where the device has `clip-distances` (pipelines.ts
// `specialise`); without it every fragment of every pass is rasterised and the ray test
// alone keeps each pixel in one pass (fragment discard), as WebGL2 does without
// WEBGL_clip_cull_distance.
//#clip enable clip_distances;

struct OctantOut {
  @builtin(position) position: vec4f,
  @location(0) color: vec4f,
  @location(1) @interpolate(flat) octant: u32,
//#clip   @builtin(clip_distances) clip: array<f32, 3>,
}

// The fragment stage sees the same locations without the clip distances (a vertex-only builtin).
struct OctantIn {
  @builtin(position) position: vec4f,
  @location(0) color: vec4f,
  @location(1) @interpolate(flat) octant: u32,
}

@vertex
fn vs_main(v: VertexIn, @builtin(instance_index) octant: u32) -> OctantOut {
  var out: OctantOut;
  out.octant = octant;
  out.color = shadeVertexPremult(v.position, v.normal);
  out.position = transformVertex(v.position);
  // s_i = +1 where bit i is set (the positive side of the camera), else -1. The margin is
  // per unit of clip w, so it is a fixed angle on screen (octosort.vert).
//#clip   let s = vec3f(select(-1.0, 1.0, (octant & 1u) != 0u), select(-1.0, 1.0, (octant & 2u) != 0u), select(-1.0, 1.0, (octant & 4u) != 0u));
//#clip   let d = s * (v.position - draw.cameraModel) + draw.clipMarginPerW * out.position.w;
//#clip   out.clip = array<f32, 3>(d.x, d.y, d.z);
  return out;
}

@fragment
fn fs_main(in: OctantIn) -> @location(0) vec4f {
  if (draw.rayTest != 0u) {
    // The matrix takes WebGL's window y (up from the bottom, windowToRayMatrix); WebGPU's
    // runs down the texture, which holds rows bottom up or top down (shade.wgsl). Either map
    // sends pixel centres to pixel centres exactly.
    let ray = draw.windowToRay * vec3f(in.position.x, draw.windowYOffset + draw.windowYScale * in.position.y, 1.0);
    let pixelOctant = select(0u, 1u, ray.x > 0.0) | select(0u, 2u, ray.y > 0.0) | select(0u, 4u, ray.z > 0.0);
    if (pixelOctant != in.octant) {
      discard;
    }
  }
  return in.color;
}
