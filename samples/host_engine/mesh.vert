#version 450
// The engine's own meshes: world position, normal and colour to the fragment
// stage; the same stage, with no fragment stage, fills the shadow map.
layout(push_constant) uniform Push {
    mat4 view_proj;
    mat4 model;
} pc;
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_color;
layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec3 v_color;

void main() {
    vec4 world = pc.model * vec4(in_position, 1.0);
    v_world = world.xyz;
    v_normal = mat3(pc.model) * in_normal;
    v_color = in_color;
    gl_Position = pc.view_proj * world;
}
