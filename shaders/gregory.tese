#version 450
#extension GL_GOOGLE_include_directive : require
// Evaluates the Gregory patch at the tessellator's (u, v) with the same basis
// the CPU core uses (gregfold/gpu/gregory_basis.h, docs/gregory-patch.md#formula), relative to
// P0 as the core does. The pipeline sets the domain origin to lower-left, so
// (u, v) = gl_TessCoord.xy and ccw triangles wind counter-clockwise in
// (u, v): the front face is the side du x dv points to.
//
// Built three times: as is; with GF_CAPTURE, where every evaluated vertex is
// also appended to a storage buffer (for the GPU-equals-CPU test and any
// host that wants the tessellated surface back); and with GF_OUTLINE, the
// ink-line pass, where each vertex is pushed a few pixels along the screen
// projection of the normal that faces away from the eye and slightly back in
// depth: the shaded surface hides it except past its silhouettes, so the
// silhouettes, a fold's lip among them, are drawn as lines.
//
// Its outputs are the documented interface of gregfold/gpu/interface.glsl.
#define GF_GLSL
#include "gregfold/gpu/gregory_basis.h"
#include "gregfold/gpu/layout.h"
#define GF_INTERFACE_OUTPUTS
#include "gregfold/gpu/interface.glsl"

layout(quads, equal_spacing, ccw) in;
layout(location = 0) in vec3 c_position[];
layout(location = 1) in vec3 c_previous[]; // the previous frame's control points
layout(location = 2) in vec2 c_uv[];       // entries 0..3: the corner UVs (zeros: none uploaded)

#ifdef GF_CAPTURE
layout(std430, set = GF_CAPTURE_SET, binding = GF_CAPTURE_BINDING) buffer Capture {
    uint count;
    uint capacity;
    uint pad0;
    uint pad1;
    CapturedVertex vertices[];
} capture;
#endif

void evaluate(float u, float v, out vec3 position, out vec3 du, out vec3 dv) {
    float w[20];
    float wu[20];
    float wv[20];
    gf_gregory_basis(u, v, w, wu, wv);
    vec3 origin = c_position[0];
    position = vec3(0.0);
    du = vec3(0.0);
    dv = vec3(0.0);
    for (int k = 1; k < 20; ++k) {
        vec3 d = c_position[k] - origin;
        position += w[k] * d;
        du += wu[k] * d;
        dv += wv[k] * d;
    }
    position += origin;
}

// The previous frame's point at (u, v): its position only, relative to its
// P0 as evaluate() is.
vec3 previous_position(float u, float v) {
    float w[20];
    float wu[20];
    float wv[20];
    gf_gregory_basis(u, v, w, wu, wv);
    vec3 origin = c_previous[0];
    vec3 position = vec3(0.0);
    for (int k = 1; k < 20; ++k) position += w[k] * (c_previous[k] - origin);
    return position + origin;
}

// The garment's UV at (u, v) (gregfold/gpu/interface.glsl): bilinear in the
// corners as gregfold/patch_uv.h's uv_at, or (u, v) where all four are zero.
vec2 garment_uv(float u, float v) {
    bool none = c_uv[0] == vec2(0.0) && c_uv[1] == vec2(0.0) && c_uv[2] == vec2(0.0) && c_uv[3] == vec2(0.0);
    if (none) return vec2(u, v);
    vec2 bottom = c_uv[0] + u * (c_uv[1] - c_uv[0]);
    vec2 top = c_uv[2] + u * (c_uv[3] - c_uv[2]);
    return bottom + v * (top - bottom);
}

void main() {
    float u = gl_TessCoord.x;
    float v = gl_TessCoord.y;
    vec3 position, du, dv;
    evaluate(u, v, position, du, dv);
    vec3 n = cross(du, dv);
    if (!(length(n) > 1e-6 * length(du) * length(dv))) {
        // A collapsed edge: take the normal from just inside the patch, as
        // the CPU core does (its first step).
        vec3 p2, du2, dv2;
        evaluate(u + 1e-4 * (0.5 - u), v + 1e-4 * (0.5 - v), p2, du2, dv2);
        n = cross(du2, dv2);
    }
    float len = length(n);
    n = len > 0.0 ? n / len : vec3(0.0);

    // The patch is evaluated in its local frame; world position and normal
    // are the draw's model matrix applied (the normal by its inverse
    // transpose), so a transformed garment is lit as if its control points
    // had been transformed.
    position = (draw.model * vec4(position, 1.0)).xyz;
    du = mat3(draw.model) * du;
    dv = mat3(draw.model) * dv;
    n = mat3(draw.normal_matrix) * n;
    float world_len = length(n);
    n = world_len > 0.0 ? n / world_len : vec3(0.0);

    gf_world = position;
    gf_normal = n;
    gf_uv = garment_uv(u, v);
    gf_patch = pc.misc.w + uint(gl_PrimitiveID);
    gf_previous_world = (draw.previous_model * vec4(previous_position(u, v), 1.0)).xyz;
    gf_previous_clip = draw.previous_view_proj * vec4(gf_previous_world, 1.0);
    gl_Position = pc.view_proj * vec4(position, 1.0);
    {
        // The segments' size, for the wireframe's fade at dense levels.
        vec4 cu = pc.view_proj * vec4(position + du / max(gl_TessLevelInner[0], 1.0), 1.0);
        vec4 cv = pc.view_proj * vec4(position + dv / max(gl_TessLevelInner[1], 1.0), 1.0);
        vec2 half_px = 0.5 * vec2(pc.misc.xy);
        vec2 s0 = gl_Position.xy / gl_Position.w;
        float lu = length((cu.xy / cu.w - s0) * half_px);
        float lv = length((cv.xy / cv.w - s0) * half_px);
        gf_segment_px = (gl_Position.w > 0.0 && cu.w > 0.0 && cv.w > 0.0) ? min(lu, lv) : 0.0;
    }

#ifdef GF_OUTLINE
    vec3 away = dot(n, pc.camera.xyz - position) < 0.0 ? n : -n;
    vec4 n_clip = pc.view_proj * vec4(away, 0.0);
    vec2 dir = n_clip.xy;
    float dir_len = length(dir);
    dir = dir_len > 0.0 ? dir / dir_len : vec2(0.0);
    float pixels = gf_outline_pixels(pc.misc.z);
    gl_Position.xy += dir * (2.0 * pixels / vec2(pc.misc.xy)) * gl_Position.w;
    // Back in depth, behind the surface it outlines (reverse-Z: down).
    gl_Position.z += ((pc.misc.z & GF_SHADE_REVERSE_Z) != 0u ? -4e-4 : 4e-4) * gl_Position.w;
#endif

#ifdef GF_CAPTURE
    uint slot = atomicAdd(capture.count, 1u);
    if (slot < capture.capacity) {
        capture.vertices[slot].position_u = vec4(position, u);
        capture.vertices[slot].normal_v = vec4(n, v);
        capture.vertices[slot].patch_id = uvec4(gf_patch, 0u, 0u, 0u);
    }
#endif
}
