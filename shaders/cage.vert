#version 450
#extension GL_GOOGLE_include_directive : require
// The control cage overlay: control points as line endpoints.
#define GF_GLSL
#include "gregfold/gpu/layout.h"

layout(location = 0) in vec3 in_position;

void main() {
    gl_Position = pc.view_proj * (draw.model * vec4(in_position, 1.0));
}
