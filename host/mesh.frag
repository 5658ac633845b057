#version 450
layout(push_constant) uniform MeshPush {
    mat4 view_proj;
    vec4 color;
    vec4 light;
    vec4 misc; // z > 0: the ink pass, flat colour; w 1: soft shadow tone
} pc;

layout(location = 0) in vec3 v_normal;
layout(location = 0) out vec4 out_color;

void main() {
    if (pc.misc.z > 0.0) {
        out_color = vec4(pc.color.rgb, 1.0);
        return;
    }
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    // Two tones, like the cloth, so host meshes and garments sit together.
    float ndl = dot(n, normalize(pc.light.xyz));
    // Skin (misc.w = 1) shades light and warm, as anime draws faces, and
    // only where it turns well away from the light (ndl below -0.15), so a
    // face seen three-quarter is lit across rather than split into bands
    // where the jaw meets the cranium.
    bool skin = pc.misc.w > 0.5;
    vec3 tint = skin ? vec3(0.94, 0.80, 0.80) : vec3(0.55, 0.52, 0.68);
    vec3 c = ndl > (skin ? -0.15 : 0.15) ? pc.color.rgb : pc.color.rgb * tint;
    out_color = vec4(c, 1.0);
}
