// Shared vertex shading (report section 4.7, getVertexColorPremult), included by every
// method's vertex shader. The output colour is premultiplied by uAlpha; the specular term
// is added afterwards and NOT multiplied by alpha, so highlights blend additively.
//
// uShading: 0 = lit (the original's shading), 1 = position (base colour only,
// premultiplied, no edge shade, no specular): exact comparisons use position, because it
// is a pure function of the model-space position that a CPU renderer can reproduce.
// 2 = count: every fragment adds 1/255 to red with alpha 0, which the premultiplied "over"
// blend (ONE, ONE_MINUS_SRC_ALPHA) turns into a plain sum, so an RGBA8 frame's red channel
// counts the fragments drawn on each pixel (up to 255): tests measure rasterised work so.

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;

uniform mat4 uModelView;
uniform mat4 uProjection;
uniform float uAlpha;
uniform int uShading;

// The shading for a given model-view matrix (scene-scale octosort picks each vertex's object's
// matrix per vertex: src/gl/shaders/scene.vert); aPosition and aNormal are model space.
vec4 shadeVertexPremultWith(mat4 modelView) {
    vec3 baseColor = clamp(aPosition * 0.5 + 0.5, 0.0, 1.0);
    if (uShading == 2) {
        return vec4(1.0 / 255.0, 0.0, 0.0, 0.0);
    }
    if (uShading == 1) {
        return vec4(baseColor * uAlpha, uAlpha);
    }
    const vec4 lightVector = normalize(vec4(-1, 3, 1, 0));
    vec4 normVector = vec4(aNormal, 0);
    vec4 normView = normalize(modelView * normVector);
    float edgeShade = 1.0 - pow(1.0 - abs(normView.z), 2.0) * 0.7 + 0.3;
    vec4 reflectionVector = reflect(lightVector, normVector);
    vec4 reflectionView = normalize(modelView * reflectionVector);
    float specularLight = pow(max(0.0, -reflectionView.z), 30.0) * 0.5;
    return vec4(min(baseColor * edgeShade, 1.0) * uAlpha + specularLight, uAlpha);
}

vec4 shadeVertexPremult(void) {
    return shadeVertexPremultWith(uModelView);
}

vec4 transformVertex(void) {
    return uProjection * (uModelView * vec4(aPosition, 1.0));
}
