// Vertex stage of octosort:scope=scene (src/methods/octosort-scene.ts): one vertex buffer for
// the whole scene (octosort/webgl sceneVertexData). aPosition and aNormal are the vertex's
// object's model-space values (so shade.glsl colours it exactly as when the object is drawn
// alone), aWorld its world position (the space of the scene's orders and clip planes), aObject
// its object's index into uObjectModelView. Assembled after shade.glsl (and, for the clipped
// program, after the octosort vertex chunk with OCTOSORT_SCENE_CLIPPED defined). With
// OCTOSORT_SCENE_PIECES defined (raster-neutral drawing, after the piece vertex chunk of
// octosort/webgl) the buffer is scenePieceVertexData's: each piece as its source triangle,
// its three edge tests at locations 4-6.
layout(location = 2) in vec3 aWorld;
layout(location = 3) in float aObject;
#ifdef OCTOSORT_SCENE_PIECES
layout(location = 4) in vec4 aPieceEdge0;
layout(location = 5) in vec4 aPieceEdge1;
layout(location = 6) in vec4 aPieceEdge2;
#endif
uniform mat4 uObjectModelView[OCTOSORT_SCENE_OBJECTS];
out vec4 vColor;

void main(void) {
    mat4 modelView = uObjectModelView[int(aObject + 0.5)];
    vColor = shadeVertexPremultWith(modelView);
    gl_Position = uProjection * (modelView * vec4(aPosition, 1.0));
#ifdef OCTOSORT_SCENE_CLIPPED
    octosortVertex(aWorld, gl_Position);
#endif
#ifdef OCTOSORT_SCENE_PIECES
    octosortPieceVertex(aPieceEdge0, aPieceEdge1, aPieceEdge2);
#endif
}
