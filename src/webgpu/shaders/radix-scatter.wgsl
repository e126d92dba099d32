// Pass 3 of a digit: every element to its place, stably.
//   tc[d * WORKGROUP + t] = how many of thread t's 32 elements have digit d; its exclusive scan
//   in that (digit-major) order is, for (d, t), the count of the block's elements with a
//   lower digit plus those with digit d in lower threads. Minus tc[d * WORKGROUP] (the block's
//   start of digit d) it is thread t's rank among the block's digit-d elements, and
//   hist[d * numBlocks + block] (scanned) is where the block's digit-d run starts.
@group(0) @binding(1) var<storage, read> keysIn: array<u32>;
@group(0) @binding(2) var<storage, read> valuesIn: array<u32>;
@group(0) @binding(3) var<storage, read> hist: array<u32>;
@group(0) @binding(4) var<storage, read_write> keysOut: array<u32>;
@group(0) @binding(5) var<storage, read_write> valuesOut: array<u32>;

var<workgroup> tc: array<u32, 2048>;

@compute @workgroup_size(WORKGROUP)
fn main(@builtin(local_invocation_index) t: u32, @builtin(workgroup_id) wg: vec3u) {
  let block = wg.x;
  let base = block * BLOCK + t * PER_THREAD;
  var cnt: array<u32, 16>;
  var digits: array<u32, 32>;
  for (var d = 0u; d < RADIX; d++) {
    cnt[d] = 0u;
  }
  for (var i = 0u; i < PER_THREAD; i++) {
    let idx = base + i;
    if (idx < params.n) {
      let d = (keysIn[idx] >> params.shift) & 15u;
      digits[i] = d;
      cnt[d] += 1u;
    }
  }
  for (var d = 0u; d < RADIX; d++) {
    tc[d * WORKGROUP + t] = cnt[d];
  }
  workgroupBarrier();
  // Exclusive scan of tc (16 x WORKGROUP entries): thread t owns entries t * 16 .. t * 16 + 15.
  var s = 0u;
  for (var i = 0u; i < RADIX; i++) {
    s += tc[t * RADIX + i];
  }
  sums[t] = s;
  workgroupBarrier();
  scanSums(t);
  var run = sums[t] - s;
  for (var i = 0u; i < RADIX; i++) {
    let h = tc[t * RADIX + i];
    tc[t * RADIX + i] = run;
    run += h;
  }
  workgroupBarrier();
  for (var d = 0u; d < RADIX; d++) {
    cnt[d] = hist[d * params.numBlocks + block] + tc[d * WORKGROUP + t] - tc[d * WORKGROUP];
  }
  for (var i = 0u; i < PER_THREAD; i++) {
    let idx = base + i;
    if (idx < params.n) {
      let d = digits[i];
      keysOut[cnt[d]] = keysIn[idx];
      valuesOut[cnt[d]] = valuesIn[idx];
      cnt[d] += 1u;
    }
  }
}
