// gpusort batch, step 2 of 3 between the sorts: after all objects' triangles are sorted by
// distance together, each element's key becomes its object's index (found from its id, values
// are batch ids, by binary search of the objects' first ids). A second, stable sort by that
// key groups the triangles by object and keeps the distance order within each group: a
// segmented sort out of two plain LSD sorts.
struct ObjectKeyParams {
  count: u32,
  objects: u32,
}

@group(0) @binding(0) var<uniform> params: ObjectKeyParams;
/** firstIds[i]: object i's first batch id; ascending. */
@group(0) @binding(1) var<storage, read> firstIds: array<u32>;
@group(0) @binding(2) var<storage, read> values: array<u32>;
@group(0) @binding(3) var<storage, read_write> keys: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) id: vec3u) {
  let r = id.x + id.y * 65535u * 256u;
  if (r >= params.count) {
    return;
  }
  let v = values[r];
  // The last object whose first id is <= v.
  var lo = 0u;
  var hi = params.objects;
  while (hi - lo > 1u) {
    let mid = (lo + hi) / 2u;
    if (firstIds[mid] <= v) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  keys[r] = lo;
}
