// Method octosort on WebGPU, appended to shade.wgsl and octosort-octant.wgsl (the octant's
// clip distances and ray test, the same as src/gl/shaders/octosort.vert and octosort.frag).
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
//#clip   let d = octantClipDistances(octant, v.position, out.position.w);
//#clip   out.clip = array<f32, 3>(d.x, d.y, d.z);
  return out;
}

@fragment
fn fs_main(in: OctantIn) -> @location(0) vec4f {
  if (!octantRayKeeps(in.position, in.octant)) {
    discard;
  }
  return in.color;
}
