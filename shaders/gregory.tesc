#version 450
#extension GL_GOOGLE_include_directive : require
// Tessellation levels for one Gregory patch (20 control points in the
// canonical order, docs/gregory-patch.md#canonical-order). A fixed level, or
// adaptive per edge from the projected length of the edge's four boundary
// points: both patches sharing an edge hold the same four points, and the sum
// below does not depend on their order, so a shared edge always gets the same
// level and the surface has no cracks. A collapsed or non-finite patch is
// discarded (levels 0).
#define GF_GLSL
#include "gregfold/gpu/layout.h"

layout(vertices = 20) out;
layout(location = 0) in vec3 v_position[];
layout(location = 1) in vec3 v_previous[];
layout(location = 2) in vec2 v_uv[];
layout(location = 0) out vec3 c_position[];
layout(location = 1) out vec3 c_previous[];
layout(location = 2) out vec2 c_uv[];

// Control points are local: the draw's model matrix takes them to world.
vec2 to_screen(vec3 p) {
    vec4 c = pc.view_proj * (draw.model * vec4(p, 1.0));
    // Behind the eye: no meaningful projection, ask for the most detail.
    if (c.w <= 1e-6) return vec2(1e9);
    return (c.xy / c.w * 0.5 + 0.5) * vec2(pc.misc.xy);
}

float edge_level(int i0, int i1, int i2, int i3) {
    precise vec2 s0 = to_screen(v_position[i0]);
    precise vec2 s1 = to_screen(v_position[i1]);
    precise vec2 s2 = to_screen(v_position[i2]);
    precise vec2 s3 = to_screen(v_position[i3]);
    // (end segments) + middle: the same sum when the edge is read backwards.
    precise float len = (length(s0 - s1) + length(s2 - s3)) + length(s1 - s2);
    precise float segments = len / max(pc.base_color.a, 1e-3);
    // Not a finite number (points near float's range project to infinities,
    // and their differences to NaN): the largest level, as for a point
    // behind the eye. So clamp() only ever sees a finite value, and both
    // patches of a shared edge still get the same level.
    if (isnan(segments) || isinf(segments)) return pc.light.w;
    return clamp(ceil(segments), 1.0, pc.light.w);
}

// A patch that draws nothing: one whose 20 points are all one point (what
// upload() writes in place of a non-finite patch, gregfold/vulkan/patch_buffer.h),
// or, should one get here at all, one with a non-finite point.
bool discarded() {
    bool collapsed = true, finite = true;
    for (int i = 0; i < 20; ++i) {
        collapsed = collapsed && v_position[i] == v_position[0];
        finite = finite && !any(isnan(v_position[i])) && !any(isinf(v_position[i]));
    }
    return collapsed || !finite;
}

void main() {
    c_position[gl_InvocationID] = v_position[gl_InvocationID];
    c_previous[gl_InvocationID] = v_previous[gl_InvocationID];
    c_uv[gl_InvocationID] = v_uv[gl_InvocationID];
    if (gl_InvocationID == 0) {
        float l0, l1, l2, l3;
        if (discarded()) {
            l0 = l1 = l2 = l3 = 0.0; // an outer level of 0 discards the patch
        } else if (pc.camera.w > 0.0) {
            l0 = l1 = l2 = l3 = clamp(pc.camera.w, 1.0, pc.light.w);
        } else {
            l0 = edge_level(0, 4, 8, 12);   // u = 0
            l1 = edge_level(0, 1, 2, 3);    // v = 0
            l2 = edge_level(3, 7, 11, 15);  // u = 1
            l3 = edge_level(12, 13, 14, 15); // v = 1
        }
        gl_TessLevelOuter[0] = l0;
        gl_TessLevelOuter[1] = l1;
        gl_TessLevelOuter[2] = l2;
        gl_TessLevelOuter[3] = l3;
        gl_TessLevelInner[0] = max(l1, l3); // along u
        gl_TessLevelInner[1] = max(l0, l2); // along v
    }
}
