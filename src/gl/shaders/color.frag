precision highp float;

in vec4 vColor;
layout(location = 0) out vec4 outColor;

void main(void) {
    outColor = shadedFragment(vColor);
}
