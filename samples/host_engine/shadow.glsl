// The engine's lighting, shared by its mesh shader and its garment material:
// one directional light, a 3x3 PCF lookup into the shadow map (forward Z,
// the light's orthographic view-projection in Vulkan clip space).
layout(set = GF_SCENE_SET, binding = 0) uniform Scene {
    mat4 light_view_proj;
    vec4 light_direction; // xyz towards the light
} scene;
layout(set = GF_SCENE_SET, binding = 1) uniform sampler2DShadow shadow_map;

float light_visibility(vec3 world) {
    vec4 clip = scene.light_view_proj * vec4(world, 1.0);
    vec3 p = clip.xyz / clip.w;
    vec2 uv = p.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || p.z > 1.0) return 1.0;
    vec2 texel = 1.0 / vec2(textureSize(shadow_map, 0));
    float sum = 0.0;
    for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) sum += texture(shadow_map, vec3(uv + vec2(x, y) * texel, p.z));
    return sum / 9.0;
}

vec3 lit_color(vec3 albedo, vec3 normal, vec3 world) {
    vec3 n = normalize(normal);
    float ndl = max(dot(n, normalize(scene.light_direction.xyz)), 0.0);
    return albedo * (0.32 + 0.68 * ndl * light_visibility(world));
}
