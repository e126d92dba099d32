// The default scene material: each mesh's colour and opacity (MeshBasicMaterial's, unlit).
void main() {
    gl_Position = octosortClipPosition();
}
