# ctest driver: builds and runs tests/consumer against Gregfold.
#   MODE=install: cmake --install the main build into a fresh prefix, then
#                 find_package(Gregfold) from it.
#   MODE=subdirectory: add_subdirectory() of the source tree.
#   MODE=without_vulkan / without_gltf: configure, build and install the
#                 libraries with one of them switched off; none of its headers
#                 may be installed (no consumer is built).
# Inputs: MODE, SOURCE_DIR (repository root), BUILD_DIR (main build), WORK_DIR.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    list(JOIN ARGV " " cmd)
    message(FATAL_ERROR "failed (${rc}): ${cmd}")
  endif()
endfunction()

# Headers each library installs (one of each), and where.
set(core_header gregfold/patch.h)
set(gltf_header gregfold/gltf.h)
set(vulkan_header gregfold/vulkan/renderer.h)
set(gpu_header gregfold/gpu/layout.h) # installed with the Vulkan layer

function(expect_headers prefix)
  cmake_parse_arguments(E "" "" "PRESENT;ABSENT" ${ARGN})
  foreach(h IN LISTS E_PRESENT)
    if(NOT EXISTS "${prefix}/include/${h}")
      message(FATAL_ERROR "install did not put ${h} under ${prefix}/include")
    endif()
  endforeach()
  foreach(h IN LISTS E_ABSENT)
    if(EXISTS "${prefix}/include/${h}")
      message(FATAL_ERROR "install put ${h} under ${prefix}/include, but its library was not built")
    endif()
  endforeach()
endfunction()

if(MODE STREQUAL "without_vulkan" OR MODE STREQUAL "without_gltf")
  # A library switched off installs none of its headers.
  if(MODE STREQUAL "without_vulkan")
    set(options -DGREGFOLD_BUILD_VULKAN=OFF -DGREGFOLD_BUILD_GLTF=ON)
    set(present ${core_header} ${gltf_header})
    set(absent ${vulkan_header} ${gpu_header})
  else()
    set(options -DGREGFOLD_BUILD_VULKAN=ON -DGREGFOLD_BUILD_GLTF=OFF)
    set(present ${core_header} ${vulkan_header} ${gpu_header})
    set(absent ${gltf_header})
  endif()
  run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/lib" -DCMAKE_BUILD_TYPE=Release ${options}
      -DGREGFOLD_BUILD_TESTS=OFF -DGREGFOLD_BUILD_SAMPLES=OFF -DGREGFOLD_BUILD_BENCHMARKS=OFF -DGREGFOLD_INSTALL=ON)
  run(${CMAKE_COMMAND} --build "${WORK_DIR}/lib" -j 2)
  run(${CMAKE_COMMAND} --install "${WORK_DIR}/lib" --prefix "${WORK_DIR}/prefix")
  expect_headers("${WORK_DIR}/prefix" PRESENT ${present} ABSENT ${absent})
  return()
endif()

if(MODE STREQUAL "install")
  run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
  expect_headers("${WORK_DIR}/prefix" PRESENT ${core_header} ${gltf_header} ${vulkan_header} ${gpu_header})
  if(NOT EXISTS "${WORK_DIR}/prefix/share/doc/gregfold/LICENSE")
    message(FATAL_ERROR "install did not put the licence under share/doc/gregfold")
  endif()
  run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/consumer" -B "${WORK_DIR}/build"
      -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix")
else()
  run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/consumer" -B "${WORK_DIR}/build"
      -DCMAKE_BUILD_TYPE=Release "-DGREGFOLD_SOURCE_DIR=${SOURCE_DIR}")
endif()
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build" -j 2)
run("${WORK_DIR}/build/consumer")
