// Pass 2 of a digit: exclusive scan of hist (16 x numBlocks entries) in place, by one
// workgroup: each thread sums a contiguous chunk, the workgroup scans the 128 chunk sums,
// each thread writes its chunk's running offsets. Any size works; the serial chunk is
// ceil(16 * numBlocks / 128) entries (33 for 2^20 keys).
@group(0) @binding(1) var<storage, read_write> hist: array<u32>;

@compute @workgroup_size(WORKGROUP)
fn main(@builtin(local_invocation_index) t: u32) {
  let total = RADIX * params.numBlocks;
  let per = (total + WORKGROUP - 1u) / WORKGROUP;
  let start = t * per;
  var s = 0u;
  for (var i = 0u; i < per; i++) {
    let k = start + i;
    if (k < total) {
      s += hist[k];
    }
  }
  sums[t] = s;
  workgroupBarrier();
  scanSums(t);
  var run = sums[t] - s;
  for (var i = 0u; i < per; i++) {
    let k = start + i;
    if (k < total) {
      let h = hist[k];
      hist[k] = run;
      run += h;
    }
  }
}
