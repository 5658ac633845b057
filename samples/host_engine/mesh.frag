#version 450
#extension GL_GOOGLE_include_directive : require
#define GF_SCENE_SET 0
#include "shadow.glsl"
layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec3 v_color;
layout(location = 0) out vec4 out_color;

void main() {
    out_color = vec4(lit_color(v_color, v_normal, v_world), 1.0);
}
