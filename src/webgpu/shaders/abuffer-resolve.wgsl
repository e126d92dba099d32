// A-buffer resolve: a full-screen triangle (scissored to the tile) that gathers its pixel's
// list (abuffer-build.wgsl has the node layout), sorts it front to back by (depth ascending,
// triangle descending) and composites front to back in float32, then blends the result over
// the target (ONE, ONE_MINUS_SRC_ALPHA).
//
// The tie order is peel's (peel.frag): of fragments at equal depth, the later-submitted
// triangle (larger index in the frame) is in front, as blending in submission order puts it.
// The under-blend per layer, acc += (1 - acc.a) c, is peel's accumulation, in float32 as its
// RGBA32F target.
//
// At most MAX_LAYERS fragments per pixel are sorted (peel's default cap, 128): a pixel with
// more is counted in stats[1] and the method reports the frame as capped; stats[0] is the
// largest list length seen (the frame's layer count).
struct ABuffer {
  width: u32,
  tileY0: u32,
  tileRows: u32,
  capacity: u32,
}

const MAX_LAYERS: u32 = 128u;

@group(0) @binding(0) var<uniform> ab: ABuffer;
@group(0) @binding(1) var<storage, read> heads: array<u32>;
@group(0) @binding(2) var<storage, read> nodes: array<u32>;
@group(0) @binding(3) var<storage, read_write> stats: array<atomic<u32>, 2>;

@vertex
fn vs_main(@builtin(vertex_index) v: u32) -> @builtin(position) vec4f {
  // One triangle covering the viewport: (-1,-1), (3,-1), (-1,3).
  let x = f32((v << 1u) & 2u) * 2.0 - 1.0;
  let y = f32(v & 2u) * 2.0 - 1.0;
  return vec4f(x, y, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) position: vec4f) -> @location(0) vec4f {
  let pixel = (u32(position.y) - ab.tileY0) * ab.width + u32(position.x);
  var depth: array<f32, MAX_LAYERS>;
  var triangle: array<u32, MAX_LAYERS>;
  var node: array<u32, MAX_LAYERS>;
  var n = 0u;
  var count = 0u;
  var ptr = heads[pixel];
  while (ptr != 0u) {
    let base = (ptr - 1u) * 5u;
    if (n < MAX_LAYERS) {
      // Insertion into the sorted prefix: front (small depth; at equal depth, large triangle) first.
      let d = bitcast<f32>(nodes[base + 2u]);
      let t = nodes[base + 3u];
      var k = n;
      while (k > 0u && (depth[k - 1u] > d || (depth[k - 1u] == d && triangle[k - 1u] < t))) {
        depth[k] = depth[k - 1u];
        triangle[k] = triangle[k - 1u];
        node[k] = node[k - 1u];
        k -= 1u;
      }
      depth[k] = d;
      triangle[k] = t;
      node[k] = base;
      n += 1u;
    }
    count += 1u;
    ptr = nodes[base + 4u];
  }
  if (count > 0u) {
    atomicMax(&stats[0], count);
  }
  if (count > MAX_LAYERS) {
    atomicAdd(&stats[1], 1u);
  }
  var acc = vec4f(0.0);
  for (var i = 0u; i < n; i++) {
    let c = vec4f(unpack2x16float(nodes[node[i]]), unpack2x16float(nodes[node[i] + 1u]));
    acc += (1.0 - acc.a) * c;
  }
  return acc;
}
