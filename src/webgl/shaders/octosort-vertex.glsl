// octosort's vertex chunk (octosort/webgl): include it in your vertex shader after the
// prelude (OctosortDrawer.vertexPrelude, which goes right after #version) and call
//   octosortVertex(modelPosition, gl_Position);
// once gl_Position is set, with the vertex's MODEL-space position (the space the orders and
// the camera uniform live in).
//
// Each draw of a clipped plan is one octant pass. Its octant comes from gl_DrawID (one
// multi-draw per object, OCTOSORT_MULTI_DRAW) or from element 0 of the same uniform (one draw
// per pass). With OCTOSORT_CLIP_DISTANCE, three clip planes through the model-space camera cut
// the pass to its octant, so fragments outside it are never rasterised. Each plane is widened
// outwards by a margin proportional to the vertex's clip w:
//   d_i = s_i (p_i - c_i) + octosort_clipMarginPerW * w.
// Both terms are affine in p and vanish at the camera (w = 0 there), so the boundary d_i = 0
// is again a plane through the camera, turned outwards by a fixed ANGLE: on screen it is the
// octant line pushed out by a fixed number of pixels (a quarter pixel by default), far above
// the rasteriser's vertex snapping (1/16 to 1/256 px). A margin in model units would shrink
// to nothing on screen for distant geometry, and a pixel centre on an octant line would then
// be lost to snapping in both passes (a hole). Fragments inside the margin are rasterised in
// both neighbouring passes; the fragment chunk keeps each in exactly one.
//
// Plain draws (outside orders, single passes) run the same shader with the clip distances
// disabled by the drawer, so what is written to gl_ClipDistance there is ignored.
//
// Uniforms (set by OctosortDrawer.draw on the program in use):
//   octosort_cameraModel     vec3    the camera in model space
//   octosort_clipMarginPerW  float   the margin per unit of clip w, in model units
//   octosort_octants[8]      int[8]  the octant (0..7, bit i set = positive side on axis i) of draw i
// Varying (read by the fragment chunk): flat int octosort_vOctant.
uniform vec3 octosort_cameraModel;
uniform float octosort_clipMarginPerW;
uniform int octosort_octants[8];
flat out int octosort_vOctant;

void octosortVertex(vec3 modelPosition, vec4 clipPosition) {
#ifdef OCTOSORT_MULTI_DRAW
    int octant = octosort_octants[gl_DrawID];
#else
    int octant = octosort_octants[0];
#endif
    octosort_vOctant = octant;
#ifdef OCTOSORT_CLIP_DISTANCE
    // s_i = +1 where bit i is set (the positive side of the camera), else -1.
    vec3 s = vec3((octant & 1) != 0 ? 1.0 : -1.0, (octant & 2) != 0 ? 1.0 : -1.0, (octant & 4) != 0 ? 1.0 : -1.0);
    vec3 d = s * (modelPosition - octosort_cameraModel) + octosort_clipMarginPerW * clipPosition.w;
    gl_ClipDistance[0] = d.x;
    gl_ClipDistance[1] = d.y;
    gl_ClipDistance[2] = d.z;
#endif
}
