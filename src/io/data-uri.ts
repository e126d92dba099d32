// base64 `data:` URIs, the only encoding glTF writers use to embed buffers in a .gltf.

/** The bytes of a base64 `data:` URI; throws Error with a short reason otherwise. */
export function decodeDataUri(uri: string): Uint8Array<ArrayBuffer> {
  const comma = uri.indexOf(',');
  if (!uri.startsWith('data:') || comma < 0) throw new Error('not a data: URI');
  if (!/;base64$/i.test(uri.slice(0, comma))) throw new Error('only base64 data: URIs are supported');
  let text: string;
  try {
    text = atob(uri.slice(comma + 1));
  } catch {
    throw new Error('data: URI is not valid base64');
  }
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) out[i] = text.charCodeAt(i);
  return out;
}
