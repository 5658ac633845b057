// Push constants shared by every Gregfold pipeline stage. The C++ mirror is
// engine/src/vulkan/push_constants.h (static_asserts keep offsets equal);
// 128 bytes, the minimum maxPushConstantsSize every Vulkan device offers.
layout(push_constant) uniform GregfoldPush {
    mat4 view_proj;   //   0: world -> Vulkan clip space (y down, depth 0..1)
    vec4 camera;      //  64: xyz camera position (world); w: fixed tessellation level, or 0 for adaptive
    vec4 base_color;  //  80: rgb cloth colour; a: target pixels per segment (adaptive)
    vec4 light;       //  96: xyz unit direction towards the light (world); w: largest tessellation level
    uvec4 misc;       // 112: x, y viewport size in pixels; z shading mode (low 8 bits) and outline
                      //      width in 1/16 pixels (above); w patch id of this draw's first patch
} pc;

// Shading modes (misc.z).
#define GF_SHADE_CEL 0u
#define GF_SHADE_NORMALS 1u
#define GF_SHADE_UV 2u
#define GF_SHADE_PATCH_ID 3u
#define GF_SHADE_FLAT 4u
