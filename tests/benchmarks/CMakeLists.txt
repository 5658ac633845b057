find_package(benchmark CONFIG REQUIRED)

add_executable(gregfold_bench_evaluate bench_evaluate.cpp)
target_link_libraries(gregfold_bench_evaluate PRIVATE gregfold::core gregfold_warnings benchmark::benchmark)

# OpenSubdiv's CPU evaluator as a baseline, when Debian's libosd-dev is there.
# Its OpenSubdivConfig.cmake names a static library the package does not
# ship, so the shared libraries are linked directly.
find_path(GREGFOLD_OSD_INCLUDE_DIR opensubdiv/osd/cpuEvaluator.h)
find_library(GREGFOLD_OSD_CPU_LIBRARY osdCPU)
find_library(GREGFOLD_OSD_GPU_LIBRARY osdGPU)
if(GREGFOLD_OSD_INCLUDE_DIR AND GREGFOLD_OSD_CPU_LIBRARY)
  target_include_directories(gregfold_bench_evaluate SYSTEM PRIVATE ${GREGFOLD_OSD_INCLUDE_DIR})
  target_link_libraries(gregfold_bench_evaluate PRIVATE ${GREGFOLD_OSD_CPU_LIBRARY})
  if(GREGFOLD_OSD_GPU_LIBRARY)
    target_link_libraries(gregfold_bench_evaluate PRIVATE ${GREGFOLD_OSD_GPU_LIBRARY})
  endif()
  target_compile_definitions(gregfold_bench_evaluate PRIVATE GREGFOLD_HAVE_OPENSUBDIV=1)
  message(STATUS "Gregfold: benchmarks compare with OpenSubdiv (${GREGFOLD_OSD_CPU_LIBRARY})")
else()
  message(STATUS "Gregfold: OpenSubdiv not found (libosd-dev); the evaluation benchmark runs without it")
endif()

if(TARGET gregfold_headless)
  add_executable(gregfold_bench_render bench_render.cpp)
  target_link_libraries(gregfold_bench_render PRIVATE gregfold_headless gregfold_warnings)

  # The render benchmark runs end to end (a functional check; its timings are
  # not asserted: speed is read from its printed figures).
  if(GREGFOLD_BUILD_TESTS)
    set(bench_env "XDG_RUNTIME_DIR=/tmp")
    if(EXISTS /usr/share/vulkan/icd.d/lvp_icd.x86_64.json)
      list(APPEND bench_env "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
    endif()
    add_test(NAME Benchmarks.RenderBenchmarkRuns COMMAND gregfold_bench_render --patches 4 --levels 4 --seconds 0)
    set_tests_properties(Benchmarks.RenderBenchmarkRuns PROPERTIES ENVIRONMENT "${bench_env}"
      PASS_REGULAR_EXPRESSION "mesh CPU tessellation")
  endif()
endif()

add_executable(gregfold_bench_sleeve bench_sleeve.cpp)
target_link_libraries(gregfold_bench_sleeve PRIVATE gregfold::core gregfold_warnings benchmark::benchmark)

# The 10,000-patch frame and connect_all alone, today's code (a copy in the
# file) against the library's, one and two threads.
add_executable(gregfold_bench_frame bench_frame.cpp)
target_link_libraries(gregfold_bench_frame PRIVATE gregfold::core gregfold_gpu_headers gregfold_warnings benchmark::benchmark)

# The frame's kernels one at a time (connect_all's, the body push, the areas,
# the skinning), through the core's internal headers.
add_executable(gregfold_bench_kernels bench_kernels.cpp)
target_link_libraries(gregfold_bench_kernels PRIVATE gregfold::core gregfold_warnings benchmark::benchmark)

if(TARGET gregfold_gltf)
  add_executable(gregfold_bench_import bench_import.cpp)
  target_link_libraries(gregfold_bench_import PRIVATE gregfold::gltf gregfold_warnings benchmark::benchmark)
endif()

# The cloth comparison against Bullet's soft bodies (optional: Debian's libbullet-dev).
option(GREGFOLD_WITH_BULLET "Build the Bullet soft-body comparison (needs libbullet-dev)" ON)
if(GREGFOLD_WITH_BULLET AND TARGET gregfold_headless)
  find_path(GREGFOLD_BULLET_INCLUDE btBulletDynamicsCommon.h PATH_SUFFIXES bullet)
  set(bullet_libs)
  foreach(lib BulletSoftBody BulletDynamics BulletCollision LinearMath)
    find_library(GREGFOLD_BULLET_${lib} ${lib})
    list(APPEND bullet_libs ${GREGFOLD_BULLET_${lib}})
  endforeach()
  if(GREGFOLD_BULLET_INCLUDE AND GREGFOLD_BULLET_BulletSoftBody)
    add_executable(gregfold_bench_cloth bench_cloth.cpp)
    target_include_directories(gregfold_bench_cloth SYSTEM PRIVATE ${GREGFOLD_BULLET_INCLUDE})
    target_link_libraries(gregfold_bench_cloth PRIVATE gregfold_headless gregfold::core ${bullet_libs} gregfold_warnings)
    if(GREGFOLD_BUILD_TESTS)
      add_test(NAME Benchmarks.ClothComparisonRuns COMMAND gregfold_bench_cloth --frames 12)
      set_tests_properties(Benchmarks.ClothComparisonRuns PROPERTIES
        PASS_REGULAR_EXPRESSION "table complete: yes, finite geometry for the whole motion: yes" TIMEOUT 600)
    endif()
  else()
    message(STATUS "Gregfold: Bullet not found (libbullet-dev); the cloth comparison is not built")
  endif()
endif()
