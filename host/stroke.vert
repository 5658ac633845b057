#version 450
// Strokes the host builds on the CPU as triangles, each vertex with its own
// colour and coverage: the ink line along a fold's lip (a camera-facing
// ribbon that tapers at its ends) and the shadow band under the lip.
layout(push_constant) uniform StrokePush {
    mat4 view_proj;
} pc;

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec4 in_color; // rgb, a coverage
layout(location = 2) in float in_cut;  // interpolated; fragments where it exceeds 1 are dropped (a hard edge)
layout(location = 0) out vec4 v_color;
layout(location = 1) out float v_cut;

void main() {
    v_color = in_color;
    v_cut = in_cut;
    gl_Position = pc.view_proj * vec4(in_position, 1.0);
}
