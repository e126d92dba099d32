// gpusort, step 1: one key per triangle, the `sort` method's key (core/sort/triangle-keys.ts):
// the squared distance from the model-space camera to the centroid. The radix sort is
// ascending over u32, and for non-negative floats the bit pattern orders as the value, so
// the key is its complement: ascending complements = farthest first. Values are triangle
// ids, so equal distances keep id order (the sort is stable).
// base: where this object's triangles start in the key and value arrays (0 per object; the
// object's first triangle in the frame when all objects are sorted in one batch); values are
// base + t, the triangle's id in the batch.
struct KeyParams {
  camera: vec3f,
  triangles: u32,
  base: u32,
}

@group(0) @binding(0) var<uniform> params: KeyParams;
@group(0) @binding(1) var<storage, read> positions: array<f32>;
@group(0) @binding(2) var<storage, read> indices: array<u32>;
@group(0) @binding(3) var<storage, read_write> keys: array<u32>;
@group(0) @binding(4) var<storage, read_write> values: array<u32>;

fn vertex(i: u32) -> vec3f {
  let v = indices[i] * 3u;
  return vec3f(positions[v], positions[v + 1u], positions[v + 2u]);
}

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) id: vec3u) {
  let t = id.x + id.y * 65535u * 256u;
  if (t >= params.triangles) {
    return;
  }
  let c = (vertex(3u * t) + vertex(3u * t + 1u) + vertex(3u * t + 2u)) / 3.0;
  let d = c - params.camera;
  keys[params.base + t] = ~bitcast<u32>(dot(d, d));
  values[params.base + t] = params.base + t;
}
