precision highp float;

// Fragment clipping of the published fixed-order method (report listing 5). uOctant holds
// the pass's sign bits as 0/1 per axis: 1 keeps fragments on the positive side of the camera
// (p > c), 0 keeps the rest (p <= c). A fragment exactly on a plane (p == c) belongs to the
// negative side, so every fragment lands in exactly one of the 8 passes.
uniform vec3 uCameraModel;
uniform vec3 uOctant;

in vec4 vColor;
in vec3 vModelCoord;
layout(location = 0) out vec4 outColor;

void main(void) {
    bvec3 positiveSide = greaterThan(vModelCoord, uCameraModel);
    if (any(notEqual(bvec3(uOctant), positiveSide))) discard;
    outColor = shadedFragment(vColor);
}
