// The typed-array memory an object keeps alive: walks its own properties (class fields,
// private ones included: TypeScript's `private` is an ordinary property at run time), arrays,
// Maps and Sets, and sums each distinct ArrayBuffer once. Objects in `skip` (the GL context,
// the app's own mesh) are not entered. What the memory accounting claims is checked against it.

export function retainedBuffers(root: unknown, skip: ReadonlyArray<unknown> = []): Set<ArrayBufferLike> {
  const seen = new Set<unknown>(skip);
  const buffers = new Set<ArrayBufferLike>();
  const stack: unknown[] = [root];
  while (stack.length) {
    const v = stack.pop();
    if (v === null || typeof v !== 'object' || seen.has(v)) continue;
    seen.add(v);
    if (ArrayBuffer.isView(v)) {
      buffers.add(v.buffer);
      continue;
    }
    if (v instanceof ArrayBuffer) {
      buffers.add(v);
      continue;
    }
    if (v instanceof Map) for (const [k, x] of v) stack.push(k, x);
    else if (v instanceof Set) for (const x of v) stack.push(x);
    for (const key of Object.getOwnPropertyNames(v)) {
      const d = Object.getOwnPropertyDescriptor(v, key);
      if (d && 'value' in d) stack.push(d.value);
    }
  }
  return buffers;
}

/** Bytes of the distinct ArrayBuffers reachable from `root` (see retainedBuffers). */
export function retainedBytes(root: unknown, skip: ReadonlyArray<unknown> = []): number {
  let n = 0;
  for (const b of retainedBuffers(root, skip)) n += b.byteLength;
  return n;
}
