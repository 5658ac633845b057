// gregfold/gpu/interface.glsl: what the library's tessellation evaluation
// stage (shaders/gregory.tese) hands to the fragment stage, the inputs of
// the library's cel shading and of a host's own material
// (shaders/README.md#a-hosts-own-material).
//
// A fragment shader includes it (with shaders/include on glslang's include
// path, GL_GOOGLE_include_directive) and gets the inputs below as gf_world,
// gf_normal, ...; a tessellation evaluation stage of the host's own defines
// GF_INTERFACE_OUTPUTS first and gets them as outputs to write. Declaring
// them all keeps the stages' interfaces matched location for location.
//
// Every vector is in world space: the draw's model matrix applied
// (DrawSettings::model; normals by its inverse transpose).
#ifndef GREGFOLD_GPU_INTERFACE_GLSL
#define GREGFOLD_GPU_INTERFACE_GLSL

#define GF_LOC_WORLD 0          // vec3: the surface point, world
#define GF_LOC_NORMAL 1         // vec3: unit normal, world, the side du x dv points to (not turned to the viewer)
#define GF_LOC_UV 2             // vec2: the garment's UV (TEXCOORD_0), see below
#define GF_LOC_PATCH 3          // uint, flat: the patch's index in its patch buffer
#define GF_LOC_SEGMENT_PX 4     // float: a tessellated segment's length on screen, pixels (the wireframe's fade)
#define GF_LOC_PREVIOUS_WORLD 5 // vec3: the same surface point in the previous frame, world
#define GF_LOC_PREVIOUS_CLIP 6  // vec4: that point in the previous frame's clip space (motion vectors)

// gf_uv: bilinear in the patch's corner UVs (gregfold/patch_uv.h, the
// patch buffer's UV stream). A patch whose four corner UVs are all exactly
// (0, 0), which is what the stream holds where the host uploaded no UVs,
// gets its own (u, v) in 0..1 instead.
//
// Motion: gf_previous_world is the patch evaluated at the same (u, v) from
// the previous frame's control points (the patch buffer's previous region,
// or this frame's where there is none) under DrawSettings::previous_model;
// gf_previous_clip is previous_view_proj applied to it. A motion vector in
// NDC is gl_Position's xy / w (this frame, from gl_FragCoord) minus
// gf_previous_clip.xy / gf_previous_clip.w.

#ifdef GF_INTERFACE_OUTPUTS
#define GF_IO out
#else
#define GF_IO in
#endif
layout(location = GF_LOC_WORLD) GF_IO vec3 gf_world;
layout(location = GF_LOC_NORMAL) GF_IO vec3 gf_normal;
layout(location = GF_LOC_UV) GF_IO vec2 gf_uv;
layout(location = GF_LOC_PATCH) flat GF_IO uint gf_patch;
layout(location = GF_LOC_SEGMENT_PX) GF_IO float gf_segment_px;
layout(location = GF_LOC_PREVIOUS_WORLD) GF_IO vec3 gf_previous_world;
layout(location = GF_LOC_PREVIOUS_CLIP) GF_IO vec4 gf_previous_clip;
#undef GF_IO

#endif // GREGFOLD_GPU_INTERFACE_GLSL
