// Pass 1 of a digit: each block's count of each digit (radix-common.wgsl for the layout).
@group(0) @binding(1) var<storage, read> keys: array<u32>;
@group(0) @binding(2) var<storage, read_write> hist: array<u32>;

var<workgroup> counts: array<atomic<u32>, 16>;

@compute @workgroup_size(WORKGROUP)
fn main(@builtin(local_invocation_index) t: u32, @builtin(workgroup_id) wg: vec3u) {
  let block = wg.x;
  if (t < RADIX) {
    atomicStore(&counts[t], 0u);
  }
  workgroupBarrier();
  let base = block * BLOCK + t * PER_THREAD;
  for (var i = 0u; i < PER_THREAD; i++) {
    let idx = base + i;
    if (idx < params.n) {
      atomicAdd(&counts[(keys[idx] >> params.shift) & 15u], 1u);
    }
  }
  workgroupBarrier();
  if (t < RADIX) {
    hist[t * params.numBlocks + block] = atomicLoad(&counts[t]);
  }
}
