#version 450
#extension GL_GOOGLE_include_directive : require
// The compute path (gregfold/vulkan/evaluator.h): tessellates Gregory
// patches at a fixed level into the host's buffers, for devices or engines
// without tessellation shaders. Each invocation is one vertex (i, j) of one
// patch at (u, v) = (i/L, j/L), the points the tessellator's equal spacing
// gives at integer level L, evaluated with the basis the TES and the CPU core
// use (gregfold/gpu/gregory_basis.h, docs/gregory-patch.md#formula), relative
// to P0 as they do, with the TES's normal (and its step inside the patch
// where du x dv vanishes). The invocations with i < L and j < L also write
// their grid square as two triangles, (a, a+1, a+g+1) and (a, a+g+1, a+g):
// counter-clockwise in (u, v), so the front face is the side du x dv points
// to, as on the tessellation path.
//
// Workgroups: x runs over a patch's (L+1)^2 vertices, y over patches (from
// pc.patch_y_base, so that more than maxComputeWorkGroupCount[1] patches
// take several dispatches).
#define GF_GLSL
#include "gregfold/gpu/gregory_basis.h"

layout(local_size_x = 64) in;

// Every member a uint, so the C++ side (src/evaluator.cpp, EvaluatePush)
// matches by order: member n at byte 4n.
layout(push_constant) uniform EvaluatePush {
    uint patch_base;      // float index of the first patch's P0 in `patches`
    uint patch_count;     // patches this dispatch covers from patch_y_base (its workgroup rows)
    uint level;           // L
    uint flags;           // which streams are written (GF_EVAL_*)
    uint position_base;   // float index of vertex 0's x; stride in floats next
    uint position_stride;
    uint normal_base;
    uint normal_stride;
    uint uv_base;
    uint uv_stride;
    uint index_base;      // uint index of the first index written
    uint first_vertex;    // added to every index value
    uint patch_y_base;    // local patch index of workgroup row 0
    uint patch_uv_base;   // float index of the first patch's UV corner 0 in `patch_uvs`
} pc;

const uint GF_EVAL_POSITIONS = 1u;
const uint GF_EVAL_NORMALS = 2u;
const uint GF_EVAL_UVS = 4u;
const uint GF_EVAL_INDICES = 8u;

layout(std430, set = 0, binding = 0) readonly buffer Patches { float patches[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Positions { float positions[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Normals { float normals[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Uvs { float uvs[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Indices { uint indices[]; };
// The patch buffer's UV stream: 20 vec2 a patch, corners in entries 0..3.
layout(std430, set = 0, binding = 5) readonly buffer PatchUvs { float patch_uvs[]; };

// The workgroup's patch (every invocation of a workgroup evaluates the same
// one), loaded once from the storage buffer by its first 60 invocations.
shared float cage[60];

vec3 control_point(int k) {
    return vec3(cage[3 * k], cage[3 * k + 1], cage[3 * k + 2]);
}

void evaluate(float u, float v, out vec3 position, out vec3 du, out vec3 dv) {
    float w[20];
    float wu[20];
    float wv[20];
    gf_gregory_basis(u, v, w, wu, wv);
    vec3 origin = control_point(0);
    position = vec3(0.0);
    du = vec3(0.0);
    dv = vec3(0.0);
    for (int k = 1; k < 20; ++k) {
        vec3 d = control_point(k) - origin;
        position += w[k] * d;
        du += wu[k] * d;
        dv += wv[k] * d;
    }
    position += origin;
}

vec2 corner_uv(uint patch_in_range, int corner) {
    uint f = pc.patch_uv_base + patch_in_range * 40u + uint(2 * corner);
    return vec2(patch_uvs[f], patch_uvs[f + 1u]);
}

void main() {
    uint g = pc.level + 1u;
    uint vertex = gl_GlobalInvocationID.x;
    uint p = pc.patch_y_base + gl_WorkGroupID.y;
    if (gl_LocalInvocationID.x < 60u) cage[gl_LocalInvocationID.x] = patches[pc.patch_base + p * 60u + gl_LocalInvocationID.x];
    barrier();
    if (vertex >= g * g) return;
    uint i = vertex % g;
    uint j = vertex / g;
    float u = float(i) / float(pc.level);
    float v = float(j) / float(pc.level);

    vec3 position, du, dv;
    evaluate(u, v, position, du, dv);
    vec3 n = cross(du, dv);
    if (!(length(n) > 1e-6 * length(du) * length(dv))) {
        // A collapsed edge: the normal from just inside the patch, as the TES.
        vec3 p2, du2, dv2;
        evaluate(u + 1e-4 * (0.5 - u), v + 1e-4 * (0.5 - v), p2, du2, dv2);
        n = cross(du2, dv2);
    }
    float len = length(n);
    n = len > 0.0 ? n / len : vec3(0.0);

    uint out_vertex = p * g * g + vertex;
    if ((pc.flags & GF_EVAL_POSITIONS) != 0u) {
        uint o = pc.position_base + out_vertex * pc.position_stride;
        positions[o] = position.x;
        positions[o + 1u] = position.y;
        positions[o + 2u] = position.z;
    }
    if ((pc.flags & GF_EVAL_NORMALS) != 0u) {
        uint o = pc.normal_base + out_vertex * pc.normal_stride;
        normals[o] = n.x;
        normals[o + 1u] = n.y;
        normals[o + 2u] = n.z;
    }
    if ((pc.flags & GF_EVAL_UVS) != 0u) {
        // The garment's UV, as the TES computes it (gregfold/gpu/interface.glsl):
        // bilinear in the corners as gregfold/patch_uv.h's uv_at, or the
        // patch's own (u, v) where all four are zero (none uploaded).
        vec2 c0 = corner_uv(p, 0), c1 = corner_uv(p, 1), c2 = corner_uv(p, 2), c3 = corner_uv(p, 3);
        vec2 uv = vec2(u, v);
        if (!(c0 == vec2(0.0) && c1 == vec2(0.0) && c2 == vec2(0.0) && c3 == vec2(0.0))) {
            vec2 bottom = c0 + u * (c1 - c0);
            vec2 top = c2 + u * (c3 - c2);
            uv = bottom + v * (top - bottom);
        }
        uint o = pc.uv_base + out_vertex * pc.uv_stride;
        uvs[o] = uv.x;
        uvs[o + 1u] = uv.y;
    }
    if ((pc.flags & GF_EVAL_INDICES) != 0u && i < pc.level && j < pc.level) {
        uint a = pc.first_vertex + out_vertex;
        uint o = pc.index_base + 6u * (p * pc.level * pc.level + j * pc.level + i);
        indices[o] = a;
        indices[o + 1u] = a + 1u;
        indices[o + 2u] = a + g + 1u;
        indices[o + 3u] = a;
        indices[o + 4u] = a + g + 1u;
        indices[o + 5u] = a + g;
    }
}
