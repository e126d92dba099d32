// A-buffer build pass, appended to shade.wgsl: every fragment of every object is appended to
// its pixel's linked list; nothing is blended (the colour target's write mask is 0).
//
// Vertices are pulled from storage (the mesh's positions, normals and uint32 indices)
// in a non-indexed draw of 3T vertices, so vertex_index / 3 is the triangle: the tie-break
// identity peel gets from drawing triangle soups (src/methods/peel.ts), without the soups.
//
// Node layout: 5 u32 per node (20 bytes), node i at nodes[5 i ..]:
//   0  pack2x16float(r, g)    premultiplied colour as half floats, as peel's RGBA16F layers
//   1  pack2x16float(b, a)
//   2  bitcast<u32>(depth)    window depth, position.z
//   3  triangle               Draw.triangleBase + vertex_index / 3: the index in the frame
//   4  next                   1 + the next node's index, 0 ends the list
// heads[pixel] is 1 + the newest node's index (0: empty), pixel = (y - tileY0) * width + x.
// A fragment whose slot is at or past `capacity` writes nothing, but the counter still
// counts it, so the CPU sees the overflow (counter > capacity) and renders again.
struct ABuffer {
  width: u32,
  tileY0: u32,
  tileRows: u32,
  capacity: u32,
}

@group(1) @binding(0) var<uniform> ab: ABuffer;
@group(1) @binding(1) var<storage, read_write> counter: atomic<u32>;
@group(1) @binding(2) var<storage, read_write> heads: array<atomic<u32>>;
@group(1) @binding(3) var<storage, read_write> nodes: array<u32>;

@group(2) @binding(0) var<storage, read> positions: array<f32>;
@group(2) @binding(1) var<storage, read> normals: array<f32>;
@group(2) @binding(2) var<storage, read> indices: array<u32>;

struct BuildOut {
  @builtin(position) position: vec4f,
  @location(0) color: vec4f,
  @location(1) @interpolate(flat) triangle: u32,
}

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> BuildOut {
  let i = indices[vertex] * 3u;
  let p = vec3f(positions[i], positions[i + 1u], positions[i + 2u]);
  let n = vec3f(normals[i], normals[i + 1u], normals[i + 2u]);
  var out: BuildOut;
  out.color = shadeVertexPremult(p, n);
  out.position = transformVertex(p);
  out.triangle = draw.triangleBase + vertex / 3u;
  return out;
}

@fragment
fn fs_main(in: BuildOut) -> @location(0) vec4f {
  let slot = atomicAdd(&counter, 1u);
  if (slot < ab.capacity) {
    let pixel = (u32(in.position.y) - ab.tileY0) * ab.width + u32(in.position.x);
    let next = atomicExchange(&heads[pixel], slot + 1u);
    let base = slot * 5u;
    nodes[base] = pack2x16float(in.color.rg);
    nodes[base + 1u] = pack2x16float(in.color.ba);
    nodes[base + 2u] = bitcast<u32>(in.position.z);
    nodes[base + 3u] = in.triangle;
    nodes[base + 4u] = next;
  }
  return vec4f(0.0);
}
