// octosort/three, scene scope: the fragment side of scene-prelude.vert.glsl. Colour and
// opacity live in the fragment stage's uniforms (its own budget of vectors), one vec4 per mesh:
// rgb = the mesh's material.color (linear), a = its material.opacity.
flat in int octosortObjectId;
uniform vec4 octosortColor[OCTOSORT_OBJECTS];
