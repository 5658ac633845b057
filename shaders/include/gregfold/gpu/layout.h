// The interface between gregfold::vulkan's C++ and its shaders: the push
// constants, the per-draw data (model matrices), the shading modes and how misc.z packs them with the ink-line
// width, and the record the capturing TES appends. Written once in the common
// subset of C++ and GLSL, like gregory_basis.h: C++ includes it as is (types
// from GLM, in namespace gregfold::gpu); a shader defines GF_GLSL before
// including it and gets the push-constant block `pc`.
//
// Every member's offset is a named constant used on both sides: GLSL places
// the member there with layout(offset = ...) (glslang rejects an offset that
// breaks the member's alignment or overlaps the one before), and C++
// static_asserts that its struct puts the member at the same place.
#ifndef GREGFOLD_GPU_LAYOUT_H
#define GREGFOLD_GPU_LAYOUT_H

#ifndef GF_GLSL
#include <cstddef>
#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

namespace gregfold::gpu {
using uint = std::uint32_t;
using glm::mat4;
using glm::uvec4;
using glm::vec4;
#define GF_LAYOUT_CONST inline constexpr
#define GF_LAYOUT_FN inline
#define GF_MEMBER(type, name, off) type name;
#else
#define GF_LAYOUT_CONST const
#define GF_LAYOUT_FN
#define GF_MEMBER(type, name, off) layout(offset = off) type name;
#endif

// ---- Push constants: 128 bytes, the least maxPushConstantsSize any Vulkan
// device offers; every stage sees the same block.
#define GF_PUSH_VIEW_PROJ 0   // world -> Vulkan clip space (y down, depth 0..1)
#define GF_PUSH_CAMERA 64     // xyz camera position (world); w fixed tessellation level, 0 adaptive
#define GF_PUSH_BASE_COLOR 80 // rgb cloth colour; a target pixels per segment (adaptive levels)
#define GF_PUSH_LIGHT 96      // xyz unit direction towards the light (world); w largest tessellation level
#define GF_PUSH_MISC 112      // x, y viewport in pixels; z gf_pack_shading(); w id of the draw's first patch
#define GF_PUSH_SIZE 128

#ifndef GF_GLSL
struct PushConstants {
#else
layout(push_constant) uniform PushConstants {
#endif
    GF_MEMBER(mat4, view_proj, GF_PUSH_VIEW_PROJ)
    GF_MEMBER(vec4, camera, GF_PUSH_CAMERA)
    GF_MEMBER(vec4, base_color, GF_PUSH_BASE_COLOR)
    GF_MEMBER(vec4, light, GF_PUSH_LIGHT)
    GF_MEMBER(uvec4, misc, GF_PUSH_MISC)
#ifndef GF_GLSL
};
static_assert(sizeof(PushConstants) == GF_PUSH_SIZE, "push constants must fit the 128 bytes every device offers");
static_assert(offsetof(PushConstants, view_proj) == GF_PUSH_VIEW_PROJ);
static_assert(offsetof(PushConstants, camera) == GF_PUSH_CAMERA);
static_assert(offsetof(PushConstants, base_color) == GF_PUSH_BASE_COLOR);
static_assert(offsetof(PushConstants, light) == GF_PUSH_LIGHT);
static_assert(offsetof(PushConstants, misc) == GF_PUSH_MISC);
#else
} pc;
#endif

// Where the draw's first patch id lives (misc.w): pushed again before every
// split draw, because gl_PrimitiveID restarts at each one.
GF_LAYOUT_CONST uint GF_PUSH_PATCH_BASE = uint(GF_PUSH_MISC + 12);

// ---- Shading modes, in the low 8 bits of misc.z; the ink-line width, in
// 1/16 pixel, in the next 8; flags above them.
GF_LAYOUT_CONST uint GF_SHADE_CEL = 0u;
GF_LAYOUT_CONST uint GF_SHADE_NORMALS = 1u;
GF_LAYOUT_CONST uint GF_SHADE_UV = 2u;
GF_LAYOUT_CONST uint GF_SHADE_PATCH_ID = 3u;
GF_LAYOUT_CONST uint GF_SHADE_FLAT = 4u; // one colour: ink lines, cage
// The wireframe: base_color's lines over the cel tone, fading into it where
// the tessellated segments get shorter than a few pixels (dense levels).
GF_LAYOUT_CONST uint GF_SHADE_WIRE = 5u;
// Flags: the depth convention is reverse-Z (the ink pass pushes its lines
// back by lowering depth); the surface is inked (cel shading leaves out its
// rim band, which would run beside the ink line as a second, light rim).
GF_LAYOUT_CONST uint GF_SHADE_REVERSE_Z = 1u << 24u;
GF_LAYOUT_CONST uint GF_SHADE_INKED = 1u << 25u;

GF_LAYOUT_FN uint gf_pack_shading(uint mode, uint outline_sixteenths) { return mode | (outline_sixteenths << 8u); }
GF_LAYOUT_FN uint gf_shading_mode(uint packed) { return packed & 255u; }
GF_LAYOUT_FN float gf_outline_pixels(uint packed) { return float((packed >> 8u) & 255u) / 16.0f; }

// ---- The per-draw data (set GF_DRAW_SET, binding GF_DRAW_BINDING): what
// does not fit in the push constants, one 256-byte slot per draw in the
// renderer's ring, bound as a dynamic uniform buffer (std140; every member
// is a mat4, so std140 and C++ agree without padding).
#define GF_DRAW_SET 0
#define GF_DRAW_BINDING 1
#define GF_DRAW_MODEL 0               // local -> world (the patches' control points are local)
#define GF_DRAW_NORMAL_MATRIX 64      // inverse transpose of the model's upper 3x3, in a mat4
#define GF_DRAW_PREVIOUS_MODEL 128    // the previous frame's model matrix (motion vectors)
#define GF_DRAW_PREVIOUS_VIEW_PROJ 192 // the previous frame's world -> clip
#define GF_DRAW_SIZE 256

#ifndef GF_GLSL
struct DrawData {
#else
layout(std140, set = GF_DRAW_SET, binding = GF_DRAW_BINDING) uniform DrawData {
#endif
    GF_MEMBER(mat4, model, GF_DRAW_MODEL)
    GF_MEMBER(mat4, normal_matrix, GF_DRAW_NORMAL_MATRIX)
    GF_MEMBER(mat4, previous_model, GF_DRAW_PREVIOUS_MODEL)
    GF_MEMBER(mat4, previous_view_proj, GF_DRAW_PREVIOUS_VIEW_PROJ)
#ifndef GF_GLSL
};
static_assert(sizeof(DrawData) == GF_DRAW_SIZE);
static_assert(offsetof(DrawData, model) == GF_DRAW_MODEL);
static_assert(offsetof(DrawData, normal_matrix) == GF_DRAW_NORMAL_MATRIX);
static_assert(offsetof(DrawData, previous_model) == GF_DRAW_PREVIOUS_MODEL);
static_assert(offsetof(DrawData, previous_view_proj) == GF_DRAW_PREVIOUS_VIEW_PROJ);
#else
} draw;
#endif

// ---- The capture buffer (set GF_CAPTURE_SET, binding GF_CAPTURE_BINDING):
// a 16-byte header (count, capacity, two pad words), then one record per
// evaluated vertex.
#define GF_CAPTURE_SET 0
#define GF_CAPTURE_BINDING 0
#define GF_CAPTURE_HEADER_BYTES 16
#define GF_CAPTURED_VERTEX_BYTES 48

struct CapturedVertex {
    vec4 position_u; // xyz position (world), w u
    vec4 normal_v;   // xyz unit normal, w v
    uvec4 patch_id;  // x patch id; y, z, w zero
};
#ifndef GF_GLSL
static_assert(sizeof(CapturedVertex) == GF_CAPTURED_VERTEX_BYTES);
static_assert(offsetof(CapturedVertex, normal_v) == 16 && offsetof(CapturedVertex, patch_id) == 32);
#endif

#ifndef GF_GLSL
} // namespace gregfold::gpu
#endif

#undef GF_MEMBER
#undef GF_LAYOUT_FN
#undef GF_LAYOUT_CONST

#endif // GREGFOLD_GPU_LAYOUT_H
