// Method octosort on WebGPU drawing a split mesh raster-neutrally (option raster=neutral),
// appended to shade.wgsl, octosort-octant.wgsl and piece-edge.wgsl: the WGSL twin of octosort/webgl's piece
// chunks (src/webgl/shaders/octosort-piece-vertex.glsl and -fragment.glsl) and of the CPU's
// pieceKeeps (src/core/split/piece-clip.ts). Each piece is drawn as its source triangle (the
// very same three vertices, so the rasteriser snaps and covers exactly what it covers
// unsplit) at the piece's place in the order; the fragment stage discards what lies outside
// the piece.
//
// Vertex buffer: interleavePieceVertices (core/split/piece-stream.ts, PIECE_VERTEX_LAYOUT):
// position, normal, then the piece's three edge tests (a, b, c, w), the same on all three
// vertices of a piece. Piece t is vertices 3t, 3t + 1, 3t + 2 (its source's corners A, B, C),
// and with indexed drawing (base vertex 0) vertex_index is the index, so corner =
// vertex_index % 3 gives the reference coordinates (u, v): (0,0), (1,0), (0,1) at A, B, C,
// interpolated perspective-correct as WebGL2's smooth varying. Every piece of one source
// interpolates the same (u, v) at a pixel (same triangle, same corner values, same clipping
// within a pass), which is what makes the cut exact.
//
// Lines marked //#clip as in octosort.wgsl (the octant's clip distances); the plain pipeline
// (single-pass objects, outside orders) is built without them. Lines marked //#pieceClip with
// option pieceClip (piece-clip-distances.wgsl: each source clipped to its piece plus a band,
// in plain and clipped pipelines alike), //#clipOut where either writes clip distances: the
// method prepends CLIP_DISTANCES (3 or 6) and PIECE_CLIP_FIRST (0, or 3 after the octant's),
// octosort-pieces.ts octosortModule. The edge scales come in a second vertex buffer.
//#clipOut enable clip_distances;

struct PieceVertexIn {
  @location(0) position: vec3f,
  @location(1) normal: vec3f,
  @location(2) edge0: vec4f,
  @location(3) edge1: vec4f,
  @location(4) edge2: vec4f,
//#pieceClip   @location(5) edgeScale: vec3f,
}

struct PieceOut {
  @builtin(position) position: vec4f,
  @location(0) color: vec4f,
  @location(1) @interpolate(flat) octant: u32,
  @location(2) pieceRef: vec2f,
  @location(3) @interpolate(flat) edge0: vec4f,
  @location(4) @interpolate(flat) edge1: vec4f,
  @location(5) @interpolate(flat) edge2: vec4f,
//#clipOut   @builtin(clip_distances) clip: array<f32, CLIP_DISTANCES>,
}

struct PieceIn {
  @builtin(position) position: vec4f,
  @location(0) color: vec4f,
  @location(1) @interpolate(flat) octant: u32,
  @location(2) pieceRef: vec2f,
  @location(3) @interpolate(flat) edge0: vec4f,
  @location(4) @interpolate(flat) edge1: vec4f,
  @location(5) @interpolate(flat) edge2: vec4f,
}

@vertex
fn vs_main(v: PieceVertexIn, @builtin(vertex_index) id: u32, @builtin(instance_index) octant: u32) -> PieceOut {
  var out: PieceOut;
  out.octant = octant;
  out.color = shadeVertexPremult(v.position, v.normal);
  out.position = transformVertex(v.position);
  let corner = id % 3u;
  out.pieceRef = vec2f(select(0.0, 1.0, corner == 1u), select(0.0, 1.0, corner == 2u));
  out.edge0 = v.edge0;
  out.edge1 = v.edge1;
  out.edge2 = v.edge2;
//#clip   let d = octantClipDistances(octant, v.position, out.position.w);
//#clip   out.clip[0] = d.x;
//#clip   out.clip[1] = d.y;
//#clip   out.clip[2] = d.z;
//#pieceClip   let q = pieceClipDistances(v.edge0, v.edge1, v.edge2, v.edgeScale, out.pieceRef, out.position.w);
//#pieceClip   out.clip[PIECE_CLIP_FIRST] = q.x;
//#pieceClip   out.clip[PIECE_CLIP_FIRST + 1u] = q.y;
//#pieceClip   out.clip[PIECE_CLIP_FIRST + 2u] = q.z;
  return out;
}

@fragment
fn fs_main(in: PieceIn) -> @location(0) vec4f {
  // skipPieceTest: count shading's fragment cost (countKeepsPieceTest off), never an image.
  if (draw.skipPieceTest == 0u && !pieceKeeps(in.edge0, in.edge1, in.edge2, in.pieceRef)) {
    discard;
  }
  if (!octantRayKeeps(in.position, in.octant)) {
    discard;
  }
  return in.color;
}
