// Vertex stage of octosort:scope=scene (src/methods/octosort-scene.ts): one vertex buffer for
// the whole scene (octosort/webgl sceneVertexData). aPosition and aNormal are the vertex's
// object's model-space values (so shade.glsl colours it exactly as when the object is drawn
// alone), aWorld its world position (the space of the scene's orders and clip planes), aObject
// its object's index into uObjectModelView. Assembled after shade.glsl (and, for the clipped
// program, after the octosort vertex chunk with OCTOSORT_SCENE_CLIPPED defined). With
// OCTOSORT_SCENE_PIECES defined (raster-neutral drawing, after the piece vertex chunk of
// octosort/webgl) the buffer is scenePieceVertexData's: each piece as its source triangle,
// its three edge tests at locations 4-6; option pieceClip (the prelude's clip distances, after
// piece-clip-distances.glsl) adds each edge's gradient length at location 7
// (scenePieceEdgeScales) and clips the source to its piece plus a band (CLIP_DISTANCE3..5,
// enabled by SceneDrawer with pieceClip).
layout(location = 2) in vec3 aWorld;
layout(location = 3) in float aObject;
#ifdef OCTOSORT_SCENE_PIECES
layout(location = 4) in vec4 aPieceEdge0;
layout(location = 5) in vec4 aPieceEdge1;
layout(location = 6) in vec4 aPieceEdge2;
layout(location = 7) in vec3 aPieceEdgeScale;
// World units per clip w of the clip margin (SceneDrawer sets it with pieceClip).
uniform float uPieceMarginPerW;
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
#ifdef OCTOSORT_CLIP_DISTANCE
    octosortPieceClipDistances(aPieceEdge0, aPieceEdge1, aPieceEdge2, aPieceEdgeScale, uPieceMarginPerW);
#endif
#endif
}
