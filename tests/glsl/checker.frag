#version 450
#extension GL_GOOGLE_include_directive : require
// A host's own material, written as an engine would write one against the
// documented interface (gregfold/gpu/interface.glsl): a checker from the
// garment's UVs (TEXCOORD_0), lit by the library's light direction, with
// the material's colours in the host's descriptor set 1. Used by the test
// Golden.HostMaterialCheckerFromGarmentUvs.
#define GF_GLSL
#include "gregfold/gpu/layout.h"
#include "gregfold/gpu/interface.glsl"

layout(std140, set = 1, binding = 0) uniform Material {
    vec4 color_a;
    vec4 color_b;
    vec4 squares; // x: checker squares per UV unit
} material;

layout(location = 0) out vec4 out_color;

void main() {
    ivec2 cell = ivec2(floor(gf_uv * material.squares.x));
    vec3 base = ((cell.x + cell.y) & 1) == 0 ? material.color_a.rgb : material.color_b.rgb;
    vec3 n = normalize(gf_normal);
    if (!gl_FrontFacing) n = -n;
    out_color = vec4(base * (0.55 + 0.45 * max(dot(n, pc.light.xyz), 0.0)), 1.0);
}
