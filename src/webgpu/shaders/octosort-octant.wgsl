// The octant pass of method octosort on WebGPU, appended to shade.wgsl and shared by the
// mesh drawing (octosort.wgsl) and the raster-neutral piece drawing (octosort-piece.wgsl):
// the same clipping and ray test as src/gl/shaders/octosort.vert and octosort.frag (read
// those for why each works).
//
// The pass's octant is the draw's instance index: every pass is drawIndexed(count, 1,
// first, 0, octant), so firstInstance carries it (WebGPU has no gl_DrawID; one instance, so
// the index is exactly firstInstance).

// The three clip distances of model-space point p in octant `octant`'s pass: s_i = +1 where
// bit i is set (the positive side of the camera), else -1. The margin is per unit of clip w,
// so it is a fixed angle on screen (octosort.vert).
fn octantClipDistances(octant: u32, p: vec3f, clipW: f32) -> vec3f {
  let s = vec3f(select(-1.0, 1.0, (octant & 1u) != 0u), select(-1.0, 1.0, (octant & 2u) != 0u), select(-1.0, 1.0, (octant & 4u) != 0u));
  return s * (p - draw.cameraModel) + draw.clipMarginPerW * clipW;
}

// Whether the fragment at window position `fragPosition` belongs to octant `octant`'s pass
// (always, where the draw has no ray test). The matrix takes WebGL's window y (up from the
// bottom, windowToRayMatrix); WebGPU's runs down the texture, which holds rows bottom up or
// top down (shade.wgsl). Either map sends pixel centres to pixel centres exactly.
fn octantRayKeeps(fragPosition: vec4f, octant: u32) -> bool {
  if (draw.rayTest == 0u) {
    return true;
  }
  let ray = draw.windowToRay * vec3f(fragPosition.x, draw.windowYOffset + draw.windowYScale * fragPosition.y, 1.0);
  let pixelOctant = select(0u, 1u, ray.x > 0.0) | select(0u, 2u, ray.y > 0.0) | select(0u, 4u, ray.z > 0.0);
  return pixelOctant == octant;
}
