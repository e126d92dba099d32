// Vertex stage of method `octosort`: the project's shading (shade.glsl) plus the public
// vertex chunk of octosort/webgl (src/webgl/shaders/octosort-vertex.glsl), exactly as an app
// would use it. Assembled in octosort.ts: prelude, shade.glsl, the chunk, this file.
out vec4 vColor;

void main(void) {
    vColor = shadeVertexPremult();
    gl_Position = transformVertex();
    octosortVertex(aPosition, gl_Position);
}
