#version 450
#extension GL_GOOGLE_include_directive : require
// The compute path's mesh (gregfold/vulkan/evaluator.h) drawn as an engine
// would draw any indexed mesh, in front of the library's own fragment shader
// (shaders/gregory.frag, compiled again for the test): it writes the same
// interface the TES writes (gregfold/gpu/interface.glsl), so the two paths'
// pictures compare pixel for pixel. The mesh does not move: the previous
// frame's point is this frame's.
#define GF_GLSL
#include "gregfold/gpu/layout.h"
#define GF_INTERFACE_OUTPUTS
#include "gregfold/gpu/interface.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;

void main() {
    gf_world = in_position;
    gf_normal = in_normal;
    gf_uv = in_uv;
    gf_patch = 0u;        // unused by cel shading
    gf_segment_px = 0.0;  // the wireframe's only
    gl_Position = pc.view_proj * vec4(in_position, 1.0);
    gf_previous_world = in_position;
    gf_previous_clip = gl_Position;
}
