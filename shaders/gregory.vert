#version 450
// Control points pass through unchanged: the TCS and TES work on the cage.
// The patch streams (engine/vulkan/src/patch_buffer_impl.h): positions, the
// previous frame's positions (motion vectors), and the UV stream (20 vec2 a
// patch, the corner UVs in entries 0..3).
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_previous;
layout(location = 2) in vec2 in_uv;
layout(location = 0) out vec3 v_position;
layout(location = 1) out vec3 v_previous;
layout(location = 2) out vec2 v_uv;

void main() {
    v_position = in_position;
    v_previous = in_previous;
    v_uv = in_uv;
}
