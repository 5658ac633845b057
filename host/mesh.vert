#version 450
// The host's own geometry (torso, arm, reference meshes): indexed triangles.
layout(push_constant) uniform MeshPush {
    mat4 view_proj;
    vec4 color;      // rgb; a unused
    vec4 light;      // xyz towards the light
} pc;

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 0) out vec3 v_normal;

void main() {
    v_normal = in_normal;
    gl_Position = pc.view_proj * vec4(in_position, 1.0);
}
