#version 450
// Compiles the CPU core's Gregory basis (shaders/include/gregfold/gpu/gregory_basis.h) as GLSL,
// so the header the tessellation evaluation shader will include stays valid
// GLSL. Evaluates one (u, v) per invocation into a buffer.
#extension GL_GOOGLE_include_directive : require
#define GF_GLSL
#include "gregfold/gpu/gregory_basis.h"

layout(local_size_x = 64) in;
layout(std430, binding = 0) writeonly buffer Weights { float weights[]; };
layout(push_constant) uniform Params { uint grid; } params;

void main() {
    uint s = gl_GlobalInvocationID.x;
    if (s >= params.grid * params.grid) return;
    float u = float(s % params.grid) / float(params.grid - 1u);
    float v = float(s / params.grid) / float(params.grid - 1u);
    float w[20];
    float wu[20];
    float wv[20];
    gf_gregory_basis(u, v, w, wu, wv);
    for (int k = 0; k < 20; ++k) {
        weights[60u * s + uint(k)] = w[k];
        weights[60u * s + 20u + uint(k)] = wu[k];
        weights[60u * s + 40u + uint(k)] = wv[k];
    }
}
