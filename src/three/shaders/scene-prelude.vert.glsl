// octosort/three, scene scope (OctosortScene): what every scene material's vertex shader gets
// before its own code. The scene is ONE geometry over all meshes: `position` and `normal` are
// each vertex's mesh's MODEL-space values (as the mesh itself has them), `octosortWorld` its
// world position (the space of the scene's orders and clip planes), `octosortObject` its
// mesh's index in the scene. Per mesh, the adapter sets octosortModelView (view x matrixWorld,
// every frame) and octosortModelMatrix. 4 vertex uniform vectors per mesh: OCTOSORT_OBJECTS
// <= 48 keeps them, three's and octosort's within WebGL2's guaranteed 256.
in vec3 octosortWorld;
in float octosortObject;
uniform mat4 octosortModelView[OCTOSORT_OBJECTS];
flat out int octosortObjectId;

int octosortObjectIndex() {
    return int(octosortObject + 0.5);
}

// The vertex's clip position through its own mesh's model-view, exactly as three draws the
// mesh alone (not from the rounded world position).
vec4 octosortClipPosition() {
    return projectionMatrix * (octosortModelView[octosortObjectIndex()] * vec4(position, 1.0));
}
