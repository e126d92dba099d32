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

// Raster-neutral drawing (OctosortScene's raster 'neutral', the default): the vertex buffer is
// octosort/webgl's scenePieceVertexData, each cut piece drawn as its SOURCE triangle (the same
// corners, so the coverage is the uncut scene's) with its three edge tests, which the adapter
// hands to octosortPieceVertex (OCTOSORT_PIECE_VERTEX_CHUNK) after the material's own main.
#ifdef OCTOSORT_SCENE_PIECES
in vec4 octosortPieceEdge0;
in vec4 octosortPieceEdge1;
in vec4 octosortPieceEdge2;
#endif
