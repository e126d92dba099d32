// octosort scope=scene on WebGPU (src/webgpu/methods/octosort-scene.ts), appended to
// shade.wgsl, octosort-octant.wgsl and piece-edge.wgsl: the WGSL twin of
// src/gl/shaders/scene.vert with color.frag / scene-piece.frag (plain cells) and octosort.frag
// / octosort-piece.frag (clipped cells).
//
// One vertex buffer holds the whole cut scene (core/scene-tree/vertex-data.ts, the bytes
// WebGL2 uploads): per vertex its object's model-space position and normal (so shade.wgsl
// colours it exactly as when the object is drawn alone), its world position (the space of the
// cells' orders, of the camera in the Draw record and of the octant clip planes) and its
// object's index into sceneObjects (a float: exact up to 2^24, as WebGL2 reads it).
// Layout, floats per vertex: sceneVertexData 10 (raster=retess), scenePieceVertexData 22
// (raster=neutral: the same 10, then the piece's three edge tests at 10, 14, 18).
//
// Lines marked //#clip as in octosort.wgsl (clipped cells with the clip-distances feature);
// lines marked //#pieces only with raster=neutral (each piece drawn as its source triangle,
// the piece test keeping its part, as octosort-piece.wgsl); //#pieceClip and //#clipOut as in
// octosort-piece.wgsl (option pieceClip: each source clipped to its piece plus a band, in
// plain and clipped cells alike; the edge scales, world units, at location 7 in a second
// vertex buffer). The Draw record (group 0) is the frame's world-space view (model =
// identity): the camera, windowToRay, rayTest and the piece band; its modelView is not used
// for vertices, each picks its own object's below.
//#clipOut enable clip_distances;

// Each object's model-view, by object id (group 1; SCENE_OBJECTS is prepended by the method:
// core MAX_SCENE_OBJECTS, the WebGL2 bound, so one scene draws on both backends).
@group(1) @binding(0) var<uniform> sceneObjects: array<mat4x4f, SCENE_OBJECTS>;

struct SceneVertexIn {
  @location(0) position: vec3f,
  @location(1) normal: vec3f,
  @location(2) world: vec3f,
  @location(3) object: f32,
//#pieces   @location(4) edge0: vec4f,
//#pieces   @location(5) edge1: vec4f,
//#pieces   @location(6) edge2: vec4f,
//#pieceClip   @location(7) edgeScale: vec3f,
}

struct SceneOut {
  @builtin(position) position: vec4f,
  @location(0) color: vec4f,
  @location(1) @interpolate(flat) octant: u32,
//#pieces   @location(2) pieceRef: vec2f,
//#pieces   @location(3) @interpolate(flat) edge0: vec4f,
//#pieces   @location(4) @interpolate(flat) edge1: vec4f,
//#pieces   @location(5) @interpolate(flat) edge2: vec4f,
//#clipOut   @builtin(clip_distances) clip: array<f32, CLIP_DISTANCES>,
}

// The fragment stage's view of SceneOut (clip distances are vertex-only).
struct SceneIn {
  @builtin(position) position: vec4f,
  @location(0) color: vec4f,
  @location(1) @interpolate(flat) octant: u32,
//#pieces   @location(2) pieceRef: vec2f,
//#pieces   @location(3) @interpolate(flat) edge0: vec4f,
//#pieces   @location(4) @interpolate(flat) edge1: vec4f,
//#pieces   @location(5) @interpolate(flat) edge2: vec4f,
}

// The octant is the draw's firstInstance (octosort-octant.wgsl); plain draws carry 0 and no
// ray test. With pieces, corner = vertex_index % 3 gives the reference coordinates, as
// octosort-piece.wgsl: a cut piece owns vertices 3p..3p+2 (its source's corners A, B, C); a
// whole source's shared vertices carry "always keep" tests, so their corner does not matter.
@vertex
fn vs_main(v: SceneVertexIn, @builtin(vertex_index) id: u32, @builtin(instance_index) octant: u32) -> SceneOut {
  var out: SceneOut;
  let modelView = sceneObjects[u32(v.object + 0.5)];
  out.octant = octant;
  out.color = shadeVertexPremultWith(v.position, v.normal, modelView);
  out.position = transformVertexWith(v.position, modelView);
//#pieces   let corner = id % 3u;
//#pieces   out.pieceRef = vec2f(select(0.0, 1.0, corner == 1u), select(0.0, 1.0, corner == 2u));
//#pieces   out.edge0 = v.edge0;
//#pieces   out.edge1 = v.edge1;
//#pieces   out.edge2 = v.edge2;
//#clip   let d = octantClipDistances(octant, v.world, out.position.w);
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
fn fs_main(in: SceneIn) -> @location(0) vec4f {
//#pieces   if (draw.skipPieceTest == 0u && !pieceKeeps(in.edge0, in.edge1, in.edge2, in.pieceRef)) {
//#pieces     discard;
//#pieces   }
  if (!octantRayKeeps(in.position, in.octant)) {
    discard;
  }
  return in.color;
}
