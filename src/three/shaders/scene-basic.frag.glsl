// The default scene material: the mesh's material.color and opacity, as MeshBasicMaterial
// without maps or vertex colours, then three's output conversion and premultiplication. A GLSL3
// ShaderMaterial declares its own output; three's chunks write gl_FragColor, hence the define.
layout(location = 0) out highp vec4 pc_fragColor;
#define gl_FragColor pc_fragColor

void main() {
    gl_FragColor = octosortColor[octosortObjectId];
    #include <colorspace_fragment>
    #include <premultiplied_alpha_fragment>
}
