// The demo's WebGPU present pass: copies the offscreen target to the canvas, pixel for pixel.
// The target holds its rows bottom up, as a WebGL framebuffer does, so that SwiftShader
// rasterises exactly WebGL2's pixels (WebGpuTarget.rowsBottomUp); the canvas wants rows top
// down. textureLoad, no filtering: the canvas shows the target's bytes unchanged.
@group(0) @binding(0) var source: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
  // One triangle over the whole screen: (-1,-1), (3,-1), (-1,3).
  let p = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
  return vec4f(p * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) position: vec4f) -> @location(0) vec4f {
  let size = textureDimensions(source);
  let x = u32(position.x);
  let y = size.y - 1u - u32(position.y);
  return vec4f(textureLoad(source, vec2u(x, y), 0).rgb, 1.0);
}
