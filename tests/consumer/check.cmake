# ctest driver: builds and runs tests/consumer against Gregfold.
#   MODE=install: cmake --install the main build into a fresh prefix, then
#                 find_package(Gregfold) from it.
#   MODE=subdirectory: add_subdirectory() of the source tree.
#   MODE=without_vulkan / without_gltf: configure, build and install the
#                 libraries with one of them switched off; none of its headers
#                 may be installed (no consumer is built).
#   MODE=unknown_component: find_package(Gregfold COMPONENTS core physics)
#                 from the main build's install fails, naming 'physics'.
#   MODE=component_not_built: COMPONENTS vulkan from PREFIX (an install
#                 built without it) fails, saying so.
#   MODE=shared_soname: the core built shared has the soname SOVERSION.
#   MODE=shared_exports: the three libraries built shared and installed; the
#                 consumer links them and runs; no .so exports a symbol of
#                 nlohmann-json, tinygltf or gregfold's internal namespaces.
# Inputs: MODE, SOURCE_DIR (repository root), BUILD_DIR (main build), WORK_DIR;
# PREFIX (component_not_built); VERSION, SOVERSION, READELF (shared_soname);
# READELF (shared_exports).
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

# find_package(Gregfold COMPONENTS ...) asking for a component the prefix
# lacks must fail at configure time with `expected` in its message.
function(expect_find_fails prefix components expected)
  file(WRITE "${WORK_DIR}/probe/CMakeLists.txt"
       "cmake_minimum_required(VERSION 3.25)\nproject(GregfoldProbe LANGUAGES CXX)\n"
       "find_package(Gregfold CONFIG REQUIRED COMPONENTS ${components})\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -S "${WORK_DIR}/probe" -B "${WORK_DIR}/probe/build" "-DCMAKE_PREFIX_PATH=${prefix}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "find_package(Gregfold COMPONENTS ${components}) succeeded; it should fail:\n${out}${err}")
  endif()
  string(FIND "${out}${err}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "find_package(Gregfold COMPONENTS ${components}) failed without saying '${expected}':\n${out}${err}")
  endif()
endfunction()

if(MODE STREQUAL "unknown_component")
  run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
  expect_find_fails("${WORK_DIR}/prefix" "core physics" "Gregfold has no component 'physics'")
  return()
endif()
if(MODE STREQUAL "component_not_built")
  # PREFIX: the install of a build without gregfold::vulkan (the without_vulkan mode's).
  expect_find_fails("${PREFIX}" "core vulkan" "Gregfold's component 'vulkan' is not in this install")
  return()
endif()
if(MODE STREQUAL "shared_soname")
  # The core alone as a shared library: its soname is SOVERSION, not the full version.
  run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/lib" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON
      -DGREGFOLD_BUILD_VULKAN=OFF -DGREGFOLD_BUILD_GLTF=OFF -DGREGFOLD_BUILD_TESTS=OFF -DGREGFOLD_BUILD_SAMPLES=OFF
      -DGREGFOLD_BUILD_BENCHMARKS=OFF -DGREGFOLD_INSTALL=ON)
  run(${CMAKE_COMMAND} --build "${WORK_DIR}/lib" -j 2)
  run(${CMAKE_COMMAND} --install "${WORK_DIR}/lib" --prefix "${WORK_DIR}/prefix")
  file(GLOB_RECURSE libs "${WORK_DIR}/prefix/*/libgregfold_core.so.${VERSION}")
  if(NOT libs)
    message(FATAL_ERROR "no libgregfold_core.so.${VERSION} installed under ${WORK_DIR}/prefix")
  endif()
  list(GET libs 0 lib)
  execute_process(COMMAND ${READELF} -d "${lib}" OUTPUT_VARIABLE dynamic RESULT_VARIABLE rc)
  string(REGEX MATCH "Library soname: \\[([A-Za-z_]+\\.so[.0-9]*)\\]" _ "${dynamic}")
  if(NOT CMAKE_MATCH_1 STREQUAL "libgregfold_core.so.${SOVERSION}")
    message(FATAL_ERROR "soname of ${lib} is '${CMAKE_MATCH_1}', not libgregfold_core.so.${SOVERSION}")
  endif()
  message(STATUS "soname ${CMAKE_MATCH_1}")
  return()
endif()

if(MODE STREQUAL "shared_exports")
  run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/lib" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON
      -DGREGFOLD_BUILD_TESTS=OFF -DGREGFOLD_BUILD_SAMPLES=OFF -DGREGFOLD_BUILD_BENCHMARKS=OFF -DGREGFOLD_INSTALL=ON)
  run(${CMAKE_COMMAND} --build "${WORK_DIR}/lib" -j 2)
  run(${CMAKE_COMMAND} --install "${WORK_DIR}/lib" --prefix "${WORK_DIR}/prefix")
  foreach(lib core gltf vulkan)
    file(GLOB_RECURSE so "${WORK_DIR}/prefix/*/libgregfold_${lib}.so")
    if(NOT so)
      message(FATAL_ERROR "no libgregfold_${lib}.so installed under ${WORK_DIR}/prefix")
    endif()
    list(GET so 0 so)
    execute_process(COMMAND ${READELF} --dyn-syms -W "${so}" OUTPUT_VARIABLE table RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "readelf failed on ${so}")
    endif()
    # Defined (not UND), non-local symbols: what the library exports.
    string(REPLACE "\n" ";" rows "${table}")
    set(exported 0)
    set(leaked "")
    foreach(row IN LISTS rows)
      if(row MATCHES "^ *[0-9]+: [0-9a-f]+ +[0-9]+ [A-Z_]+ +(GLOBAL|WEAK|UNIQUE) +[A-Z]+ +[0-9]+ (.*)$")
        math(EXPR exported "${exported} + 1")
        set(name "${CMAKE_MATCH_2}")
        if(name MATCHES "nlohmann|tinygltf|8gregfold6detail|8gregfold6vulkan6detail|8gregfold11gltf_detail")
          list(APPEND leaked "${name}")
        endif()
      endif()
    endforeach()
    if(leaked)
      list(LENGTH leaked n)
      list(JOIN leaked "\n  " names)
      message(FATAL_ERROR "libgregfold_${lib}.so exports ${n} internal symbols:\n  ${names}")
    endif()
    if(exported EQUAL 0)
      message(FATAL_ERROR "libgregfold_${lib}.so exports nothing (readelf's table not parsed?)")
    endif()
    message(STATUS "libgregfold_${lib}.so exports ${exported} symbols, none internal")
  endforeach()
  run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/consumer" -B "${WORK_DIR}/build"
      -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix")
  run(${CMAKE_COMMAND} --build "${WORK_DIR}/build" -j 2)
  run("${WORK_DIR}/build/consumer")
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
