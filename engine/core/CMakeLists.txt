# gregfold::core: the CPU core. GLM is its only public dependency; it never
# includes Vulkan. nlohmann-json is used privately (header-only, build time).
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

add_library(gregfold_core
  src/body.cpp
  src/connect.cpp
  src/connect_kernels.cpp
  src/dual_quaternion_skinning.cpp
  src/evaluate.cpp
  src/fold.cpp
  src/fold_driver.cpp
  src/fold_measure.cpp
  src/garment.cpp
  src/garment_area.cpp
  src/garment_builder.cpp
  src/garment_update.cpp
  src/grid_avx2.cpp
  src/grid_avx512.cpp
  src/grid_scalar.cpp
  src/measure.cpp
  src/network.cpp
  src/network_fold.cpp
  src/network_json.cpp
  src/patch.cpp
  src/result.cpp
  src/skinning.cpp
  src/sleeve.cpp
  src/sleeve_kernels.cpp
  src/triangle_matching.cpp
)
file(GLOB core_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/gregfold/*.h)
target_sources(gregfold_core PUBLIC FILE_SET HEADERS BASE_DIRS include FILES ${core_headers})
add_library(gregfold::core ALIAS gregfold_core)
set_target_properties(gregfold_core PROPERTIES
  EXPORT_NAME core
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION})
target_compile_features(gregfold_core PUBLIC cxx_std_20)
# No interposition of the library's own functions (it relies on none): GCC
# then inlines them within their file even when built as PIC, as
# signed_distance into push_out (measured: closest_point_on_axis was 5% of
# the garment frame as a call).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU")
  target_compile_options(gregfold_core PRIVATE -fno-semantic-interposition)
endif()
target_include_directories(gregfold_core PRIVATE src)
target_link_libraries(gregfold_core
  PUBLIC glm::glm
  PRIVATE
    $<BUILD_INTERFACE:gregfold_gpu_headers>
    $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
    $<BUILD_INTERFACE:gregfold_warnings>)

# The per-frame kernels (src/isa_clones.h): no contraction into fused
# multiply-adds, so every instruction-set clone rounds as the baseline build
# does (same bits); no errno from sqrt and no floating-point traps (which
# change no value), so square roots and both sides of a select vectorise.
# connect.cpp's connect_g1, which the edge kernel falls back on and must
# match, does not contract either, whatever -march a build adds.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/connect_kernels.cpp src/measure.cpp src/sleeve_kernels.cpp
    src/body.cpp src/garment_area.cpp src/garment_update.cpp src/skinning.cpp src/dual_quaternion_skinning.cpp
    PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno;-fno-trapping-math")
  set_source_files_properties(src/connect.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()

# The grid kernels (src/grid_layout.h): -O3 whatever the build type but Debug,
# because at -O2 GCC 12 leaves their fixed-count loops rolled and they run
# at half speed (measured); each instruction-set file enables its own
# instructions with a target pragma, not a flag, so no inline function
# compiled for AVX-512 can be picked by the linker for the rest of the library.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/grid_avx2.cpp src/grid_avx512.cpp src/grid_scalar.cpp
    PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
endif()

# gregfold/version.h from the project's VERSION, installed with the headers.
configure_file(include/gregfold/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/gregfold/version.h @ONLY)
target_sources(gregfold_core PUBLIC FILE_SET HEADERS BASE_DIRS ${CMAKE_CURRENT_BINARY_DIR}/include
  FILES ${CMAKE_CURRENT_BINARY_DIR}/include/gregfold/version.h)

# Shared builds export only what the headers mark GREGFOLD_CORE_API.
gregfold_export_api(gregfold_core core) # cmake/GregfoldExportApi.cmake
