#version 450
#extension GL_GOOGLE_include_directive : require
// A host material that writes what a TAA pass reads, for the motion tests
// (MotionVectors.*): red 0.5 + the world x moved since the previous frame,
// green 0.5 + the world y, blue 0.5 + half the NDC x moved on screen.
#define GF_GLSL
#include "gregfold/gpu/layout.h"
#include "gregfold/gpu/interface.glsl"

layout(location = 0) out vec4 out_color;

void main() {
    vec2 ndc = gl_FragCoord.xy / vec2(pc.misc.xy) * 2.0 - 1.0;
    vec2 previous_ndc = gf_previous_clip.xy / gf_previous_clip.w;
    vec3 moved = gf_world - gf_previous_world;
    out_color = vec4(0.5 + moved.x, 0.5 + moved.y, 0.5 + 0.5 * (ndc.x - previous_ndc.x), 1.0);
}
