// The plain draw (method none, gpusort, and octosort's single-pass objects): shade per
// vertex, transform, blend. Appended to shade.wgsl.
struct PlainOut {
  @builtin(position) position: vec4f,
  @location(0) color: vec4f,
}

@vertex
fn vs_main(v: VertexIn) -> PlainOut {
  var out: PlainOut;
  out.color = shadeVertexPremult(v.position, v.normal);
  out.position = transformVertex(v.position);
  return out;
}

@fragment
fn fs_main(in: PlainOut) -> @location(0) vec4f {
  return in.color;
}
