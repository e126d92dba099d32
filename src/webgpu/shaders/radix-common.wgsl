// LSD radix sort of u32 keys with u32 values, 4-bit digits, written for octosort
// (radix-sort.ts explains the passes). Subgroup-free: only workgroup memory and barriers, so
// SwiftShader and every WebGPU device run it.
//
// A block is 4096 consecutive elements, one workgroup of 128 threads, each thread owning 32
// consecutive elements (thread t: block * 4096 + t * 32 + i, i in 0..32). 128 threads keep
// the scatter's workgroup memory (16 x 128 ranks + 128 sums, 8.5 KiB) within the default
// 16 KiB limit. Owning consecutive
// elements is what makes the scatter stable without any cross-thread ranking: a thread
// writes its elements of one digit in order, after those of every lower thread.
//
// hist holds 16 counts per block, digit-major: hist[d * numBlocks + b]. Scanned (exclusive)
// in that order, hist[d * numBlocks + b] is where block b's first element of digit d goes.
struct Params {
  n: u32,
  numBlocks: u32,
  shift: u32,
  pad: u32,
}

const WORKGROUP: u32 = 128u;
const PER_THREAD: u32 = 32u;
const BLOCK: u32 = 4096u;
const RADIX: u32 = 16u;

@group(0) @binding(0) var<uniform> params: Params;

var<workgroup> sums: array<u32, WORKGROUP>;

// Inclusive Hillis-Steele scan of sums[0..WORKGROUP) by the whole workgroup; every thread calls it.
fn scanSums(t: u32) {
  for (var off = 1u; off < WORKGROUP; off = off << 1u) {
    var v = 0u;
    if (t >= off) {
      v = sums[t - off];
    }
    workgroupBarrier();
    sums[t] = sums[t] + v;
    workgroupBarrier();
  }
}
