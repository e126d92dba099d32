// gpusort, step 3: the sorted index buffer, rank r drawing triangle values[r]. base: the
// object's first rank and id in a batch (0 per object); its ranks [base, base + triangles)
// hold its own ids, base + t, after the batch's stable sort by object (gpusort-object-keys.wgsl).
struct WriteParams {
  triangles: u32,
  base: u32,
}

@group(0) @binding(0) var<uniform> params: WriteParams;
@group(0) @binding(1) var<storage, read> indices: array<u32>;
@group(0) @binding(2) var<storage, read> values: array<u32>;
@group(0) @binding(3) var<storage, read_write> sorted: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) id: vec3u) {
  let r = id.x + id.y * 65535u * 256u;
  if (r >= params.triangles) {
    return;
  }
  let t = (values[params.base + r] - params.base) * 3u;
  let o = 3u * (params.base + r);
  sorted[o] = indices[t];
  sorted[o + 1u] = indices[t + 1u];
  sorted[o + 2u] = indices[t + 2u];
}
