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
endif()
