#version 450
layout(location = 0) in vec4 v_color;
layout(location = 1) in float v_cut;
layout(location = 0) out vec4 out_color;

void main() {
    // A cel-shaded edge inside a triangle: the band ends where `cut` passes 1.
    if (v_cut > 1.0) discard;
    out_color = v_color;
}
