// octosort's fragment chunk (octosort/webgl): include it in your fragment shader (after the
// precision statements) and start main() with
//   if (!octosortKeepFragment()) discard;
//
// Exactly one pass per pixel. A pixel's fragments all lie on one view ray, and the ray's
// direction from the camera decides their octant. The direction is an affine function of the
// window position: ray_model = octosort_windowToRay * (gl_FragCoord.x, gl_FragCoord.y, 1), one
// matrix per object built on the CPU from the viewport, the projection and the inverse
// model-view, so the test is one mat3 multiply and three compares. It depends on gl_FragCoord
// and uniforms only, never on an interpolated value, so every fragment of a pixel, in every
// pass of the object, gets the identical answer: one pass keeps them, the others discard them,
// with no seam and no double blend even where an octant plane runs exactly through pixel
// centres. (An interpolated direction would not do: two triangles meeting at a pixel may round
// it to different sides of a plane.) Without clip distances this test alone does the
// clipping (every fragment outside the pass's octant fails it).
//
// Uniforms (set by OctosortDrawer.draw):
//   octosort_windowToRay  mat3  window position -> model-space ray direction
//   octosort_rayTest      int   0 for plain draws (nothing to test), 1 for octant passes
uniform mat3 octosort_windowToRay;
uniform int octosort_rayTest;
flat in int octosort_vOctant;

bool octosortKeepFragment(void) {
    if (octosort_rayTest == 0) return true;
    vec3 ray = octosort_windowToRay * vec3(gl_FragCoord.xy, 1.0);
    int pixelOctant = (ray.x > 0.0 ? 1 : 0) | (ray.y > 0.0 ? 2 : 0) | (ray.z > 0.0 ? 4 : 0);
    return pixelOctant == octosort_vOctant;
}
