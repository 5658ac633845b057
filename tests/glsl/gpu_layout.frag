#version 450
// Compiles the GPU layout (shaders/include/gregfold/gpu/layout.h) as GLSL and
// uses every member, constant and function of it, so the header the shaders
// and the C++ renderer share stays valid GLSL with its explicit offsets.
#extension GL_GOOGLE_include_directive : require
#define GF_GLSL
#include "gregfold/gpu/layout.h"

layout(std430, set = GF_CAPTURE_SET, binding = GF_CAPTURE_BINDING) buffer Capture {
    uint count;
    uint capacity;
    uint pad0;
    uint pad1;
    CapturedVertex vertices[];
} capture;

layout(location = 0) out vec4 out_color;

void main() {
    uint packed = gf_pack_shading(GF_SHADE_PATCH_ID, 24u);
    bool ok = gf_shading_mode(packed) == GF_SHADE_PATCH_ID && gf_outline_pixels(packed) == 1.5 &&
              GF_PUSH_PATCH_BASE == 124u && GF_SHADE_CEL == 0u && GF_SHADE_NORMALS == 1u && GF_SHADE_UV == 2u &&
              GF_SHADE_FLAT == 4u && GF_DRAW_SET == GF_CAPTURE_SET && GF_DRAW_BINDING == 1;
    vec4 p = pc.view_proj * vec4(pc.camera.xyz, 1.0) + pc.base_color + pc.light + vec4(pc.misc) +
             draw.previous_view_proj * (draw.previous_model * (draw.normal_matrix * (draw.model * vec4(1.0))));
    out_color = ok ? p + capture.vertices[0].position_u + capture.vertices[0].normal_v + vec4(capture.vertices[0].patch_id)
                   : vec4(0.0);
}
