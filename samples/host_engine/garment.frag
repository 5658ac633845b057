#version 450
#extension GL_GOOGLE_include_directive : require
// The engine's garment material, in place of Gregfold's cel shading: its
// fabric texture mapped by the garment's UVs (glTF TEXCOORD_0), lit by its
// light and shadowed by its shadow map, from the engine's scene set bound at
// set 1 (set 0 is Gregfold's). The inputs are Gregfold's documented
// interface, gregfold/gpu/interface.glsl.
#include "gregfold/gpu/interface.glsl"
#define GF_SCENE_SET 1
#include "shadow.glsl"
layout(set = 1, binding = 2) uniform sampler2D fabric;
layout(location = 0) out vec4 out_color;

void main() {
    // Cloth is seen from both sides: light the side facing the viewer.
    vec3 n = gl_FrontFacing ? gf_normal : -gf_normal;
    vec3 albedo = texture(fabric, gf_uv).rgb;
    out_color = vec4(lit_color(albedo, n, gf_world), 1.0);
}
