#version 450
layout(push_constant) uniform MeshPush {
    mat4 view_proj;
    vec4 color;
    vec4 light;
} pc;

layout(location = 0) in vec3 v_normal;
layout(location = 0) out vec4 out_color;

void main() {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    // Two tones, like the cloth, so host meshes and garments sit together.
    float ndl = dot(n, normalize(pc.light.xyz));
    vec3 c = ndl > 0.15 ? pc.color.rgb : pc.color.rgb * vec3(0.55, 0.52, 0.68);
    out_color = vec4(c, 1.0);
}
