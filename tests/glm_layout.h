// The layout of every public struct that holds GLM types, as one
// translation unit sees it: tests/glm_layout_library.cpp computes it built
// as the libraries are (no GLM options), tests/test_glm_aligned.cpp under
// GLM_FORCE_DEFAULT_ALIGNED_GENTYPES, and the test compares the two (a
// struct the library reads at other offsets than the host wrote is the bug
// this catches). Each entry: sizeof and alignof of a struct; offsetof,
// sizeof and element size (of a std::vector's or std::array's elements) of
// each GLM member.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include "public_headers.h"

namespace gregfold_test {

struct LayoutEntry {
    std::string name;
    std::size_t value = 0;
};

template <class T> struct ElementSize { static constexpr std::size_t value = sizeof(T); };
template <class T, class A> struct ElementSize<std::vector<T, A>> { static constexpr std::size_t value = sizeof(T); };
template <class T, std::size_t N> struct ElementSize<std::array<T, N>> { static constexpr std::size_t value = sizeof(T); };

#define GF_STRUCT(T) {#T " sizeof", sizeof(T)}, {#T " alignof", alignof(T)},
#define GF_MEMBER(T, m) {#T "::" #m " offsetof", offsetof(T, m)}, {#T "::" #m " sizeof", sizeof(T::m)}, \
    {#T "::" #m " element", gregfold_test::ElementSize<std::remove_cvref_t<decltype(T::m)>>::value},

#define GF_CORE_LAYOUT \
    GF_STRUCT(gregfold::Patch) \
    GF_STRUCT(gregfold::Capsule) GF_MEMBER(gregfold::Capsule, a) GF_MEMBER(gregfold::Capsule, b) \
    GF_STRUCT(gregfold::PosedCapsule) GF_MEMBER(gregfold::PosedCapsule, a) GF_MEMBER(gregfold::PosedCapsule, b) \
    GF_STRUCT(gregfold::SurfaceSampler) GF_MEMBER(gregfold::SurfaceSampler, positions) GF_MEMBER(gregfold::SurfaceSampler, normals) \
    GF_STRUCT(gregfold::DualQuaternion) GF_MEMBER(gregfold::DualQuaternion, real) GF_MEMBER(gregfold::DualQuaternion, dual) \
    GF_STRUCT(gregfold::SurfacePoint) GF_MEMBER(gregfold::SurfacePoint, position) GF_MEMBER(gregfold::SurfacePoint, du) GF_MEMBER(gregfold::SurfacePoint, dv) GF_MEMBER(gregfold::SurfacePoint, normal) \
    GF_STRUCT(gregfold::SurfacePointD) GF_MEMBER(gregfold::SurfacePointD, position) GF_MEMBER(gregfold::SurfacePointD, du) GF_MEMBER(gregfold::SurfacePointD, dv) GF_MEMBER(gregfold::SurfacePointD, normal) \
    GF_STRUCT(gregfold::SeedFoldOptions) GF_MEMBER(gregfold::SeedFoldOptions, direction) \
    GF_STRUCT(gregfold::JointAngleDriver) GF_MEMBER(gregfold::JointAngleDriver, bone) GF_MEMBER(gregfold::JointAngleDriver, reference) \
    GF_STRUCT(gregfold::LayerSampler) GF_MEMBER(gregfold::LayerSampler, positions) GF_MEMBER(gregfold::LayerSampler, normals) GF_MEMBER(gregfold::LayerSampler, box_lo) GF_MEMBER(gregfold::LayerSampler, box_hi) \
    GF_STRUCT(gregfold::AreaHoldPlan) GF_MEMBER(gregfold::AreaHoldPlan, slide_rest) \
    GF_STRUCT(gregfold::Garment) GF_MEMBER(gregfold::Garment, cluster_move) GF_MEMBER(gregfold::Garment, slide_direction) GF_MEMBER(gregfold::Garment, class_translation) GF_MEMBER(gregfold::Garment, chunk_positions) GF_MEMBER(gregfold::Garment, chunk_normals) \
    GF_STRUCT(gregfold::GarmentFromBuildDesc) GF_MEMBER(gregfold::GarmentFromBuildDesc, lift_side) \
    GF_STRUCT(gregfold::TriangleMesh) GF_MEMBER(gregfold::TriangleMesh, positions) GF_MEMBER(gregfold::TriangleMesh, normals) GF_MEMBER(gregfold::TriangleMesh, uvs) GF_MEMBER(gregfold::TriangleMesh, joints) GF_MEMBER(gregfold::TriangleMesh, weights) \
    GF_STRUCT(gregfold::FoldWeight) GF_MEMBER(gregfold::FoldWeight, position) \
    GF_STRUCT(gregfold::NetworkFoldDesc) GF_MEMBER(gregfold::NetworkFoldDesc, lift_side) \
    GF_STRUCT(gregfold::CubicBezier) GF_MEMBER(gregfold::CubicBezier, points) \
    GF_STRUCT(gregfold::Bounds) GF_MEMBER(gregfold::Bounds, min) GF_MEMBER(gregfold::Bounds, max) \
    GF_STRUCT(gregfold::PatchUv) GF_MEMBER(gregfold::PatchUv, corners) \
    GF_STRUCT(gregfold::CageFace) GF_MEMBER(gregfold::CageFace, normal) \
    GF_STRUCT(gregfold::QuadCage) GF_MEMBER(gregfold::QuadCage, positions) GF_MEMBER(gregfold::QuadCage, joints) GF_MEMBER(gregfold::QuadCage, weights) \
    GF_STRUCT(gregfold::PointSkin) GF_MEMBER(gregfold::PointSkin, joints) GF_MEMBER(gregfold::PointSkin, weights) \
    GF_STRUCT(gregfold::SleeveDesc) GF_MEMBER(gregfold::SleeveDesc, top_center) GF_MEMBER(gregfold::SleeveDesc, axis) GF_MEMBER(gregfold::SleeveDesc, lateral) \
    GF_STRUCT(gregfold::ArmPose) GF_MEMBER(gregfold::ArmPose, joint) GF_MEMBER(gregfold::ArmPose, rotation_axis) \
    GF_STRUCT(gregfold::Sleeve) GF_MEMBER(gregfold::Sleeve, rest) GF_MEMBER(gregfold::Sleeve, lattice)

#if __has_include(<gregfold/gltf.h>)
#define GF_GLTF_LAYOUT \
    GF_STRUCT(gregfold::GltfTrs) GF_MEMBER(gregfold::GltfTrs, translation) GF_MEMBER(gregfold::GltfTrs, rotation) GF_MEMBER(gregfold::GltfTrs, scale) \
    GF_STRUCT(gregfold::GltfSkeletonNode) GF_MEMBER(gregfold::GltfSkeletonNode, local) \
    GF_STRUCT(gregfold::GltfSkinInfo) GF_MEMBER(gregfold::GltfSkinInfo, inverse_bind) GF_MEMBER(gregfold::GltfSkinInfo, world_to_mesh) \
    GF_STRUCT(gregfold::GltfChannel) GF_MEMBER(gregfold::GltfChannel, values) \
    GF_STRUCT(gregfold::GltfFoldDriver) GF_MEMBER(gregfold::GltfFoldDriver, lift_side) \
    GF_STRUCT(gregfold::GltfPoseScratch) GF_MEMBER(gregfold::GltfPoseScratch, world) \
    GF_STRUCT(gregfold::LimitCage) GF_MEMBER(gregfold::LimitCage, positions)
#else
#define GF_GLTF_LAYOUT
#endif

#if __has_include(<gregfold/vulkan/renderer.h>)
#define GF_VULKAN_LAYOUT \
    GF_STRUCT(gregfold::vulkan::DrawSettings) GF_MEMBER(gregfold::vulkan::DrawSettings, view_proj) GF_MEMBER(gregfold::vulkan::DrawSettings, model) GF_MEMBER(gregfold::vulkan::DrawSettings, previous_model) GF_MEMBER(gregfold::vulkan::DrawSettings, previous_view_proj) GF_MEMBER(gregfold::vulkan::DrawSettings, camera_position) GF_MEMBER(gregfold::vulkan::DrawSettings, light_direction) GF_MEMBER(gregfold::vulkan::DrawSettings, base_color) GF_MEMBER(gregfold::vulkan::DrawSettings, outline_color) GF_MEMBER(gregfold::vulkan::DrawSettings, wire_color) GF_MEMBER(gregfold::vulkan::DrawSettings, cage_color)
#else
#define GF_VULKAN_LAYOUT
#endif

// This translation unit's view.
// offsetof on the structs that hold std::vector (not standard-layout by the
// letter) is conditionally supported; GCC and Clang give the member's offset
// (tests/CMakeLists.txt silences -Winvalid-offsetof for the two files).
#define GF_LAYOUT_HERE() \
    std::vector<gregfold_test::LayoutEntry> { GF_CORE_LAYOUT GF_GLTF_LAYOUT GF_VULKAN_LAYOUT }

// The libraries' view (tests/glm_layout_library.cpp, built without GLM options).
std::vector<LayoutEntry> library_layout();

} // namespace gregfold_test
