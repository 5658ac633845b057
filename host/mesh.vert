#version 450
// The host's own geometry (torso, arm, reference meshes): indexed triangles.
// With misc.z > 0 it is the ink pass (an inverted hull, drawn with front
// faces culled): each vertex is pushed misc.z pixels out along the screen
// projection of its normal and a little back in depth, so only the rim past
// the mesh's silhouette shows, an ink line of even width on screen.
layout(push_constant) uniform MeshPush {
    mat4 view_proj;
    vec4 color;      // rgb; a unused
    vec4 light;      // xyz towards the light
    vec4 misc;       // x, y viewport in pixels; z ink width in pixels (0: shaded); w 1: soft shadow tone
} pc;

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 0) out vec3 v_normal;

void main() {
    v_normal = in_normal;
    gl_Position = pc.view_proj * vec4(in_position, 1.0);
    if (pc.misc.z > 0.0) {
        vec2 dir = (pc.view_proj * vec4(in_normal, 0.0)).xy;
        float len = length(dir);
        dir = len > 0.0 ? dir / len : vec2(0.0);
        gl_Position.xy += dir * (2.0 * pc.misc.z / pc.misc.xy) * gl_Position.w;
        gl_Position.z += 2e-4 * gl_Position.w;
    }
}
