#version 450
#extension GL_GOOGLE_include_directive : require
#define GF_GLSL
#include "gregfold/gpu/layout.h"

layout(location = 0) out vec4 out_color;

void main() {
    out_color = vec4(pc.base_color.rgb, 1.0);
}
