# Fuzzing (tests/fuzz/README.md). Two ways in:
#
# - Configured on its own, this folder is the libFuzzer build, clang only:
#     cmake -S tests/fuzz -B build-fuzzers -DCMAKE_CXX_COMPILER=clang++-14
#   It adds the project above with every library instrumented
#   (-fsanitize=fuzzer-no-link,address,undefined) and builds one fuzzer per
#   harness: gregfold_fuzz_network_json, gregfold_fuzz_gltf, gregfold_fuzz_glb.
#   tests/fuzz/run.sh configures, builds and runs them.
# - Added by tests/CMakeLists.txt (the ordinary build, any compiler), it
#   builds the same harnesses with replay_main.cpp and runs them over the
#   seed corpus and the kept regression inputs as ctest tests (Fuzz.*).
cmake_minimum_required(VERSION 3.25)

set(gregfold_fuzz_dir ${CMAKE_CURRENT_LIST_DIR})

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(GregfoldFuzz LANGUAGES CXX)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "The fuzzers need clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++-14 "
                        "(Debian packages clang-14 and libclang-rt-14-dev), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Fuzz CACHE STRING "Build type" FORCE)
  endif()
  # Optimised, with debug information and assertions on.
  set(CMAKE_CXX_FLAGS_FUZZ "-O1 -g" CACHE STRING "Flags of the Fuzz build type")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # The project under test: its libraries only.
  set(GREGFOLD_BUILD_TESTS OFF)
  set(GREGFOLD_BUILD_SAMPLES OFF)
  set(GREGFOLD_BUILD_BENCHMARKS OFF)
  set(GREGFOLD_BUILD_VULKAN OFF)
  set(GREGFOLD_INSTALL OFF)
  add_subdirectory(${gregfold_fuzz_dir}/../.. gregfold EXCLUDE_FROM_ALL)
  set(gregfold_fuzz_libfuzzer ON)
else()
  set(gregfold_fuzz_libfuzzer OFF)
endif()

find_package(nlohmann_json 3 CONFIG REQUIRED) # the parse-tree reader the JSON harness compares against

# One harness: a libFuzzer binary in the fuzz build, a replay test otherwise.
function(gregfold_fuzz_harness name source corpus)
  if(gregfold_fuzz_libfuzzer)
    set(target gregfold_fuzz_${name})
    add_executable(${target} ${source})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target gregfold_fuzz_replay_${name})
    add_executable(${target} ${source} ${gregfold_fuzz_dir}/replay_main.cpp)
  endif()
  target_link_libraries(${target} PRIVATE ${ARGN} gregfold_warnings)
  if(NOT gregfold_fuzz_libfuzzer)
    add_test(NAME Fuzz.SeedsAndRegressions_${name}
      COMMAND ${target} ${gregfold_fuzz_dir}/corpus/${corpus} ${gregfold_fuzz_dir}/regressions/${name})
    set_tests_properties(Fuzz.SeedsAndRegressions_${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "inputs, every invariant held" TIMEOUT 300)
  endif()
endfunction()

gregfold_fuzz_harness(network_json ${gregfold_fuzz_dir}/fuzz_network_json.cpp network_json
  gregfold::core nlohmann_json::nlohmann_json)
if(TARGET gregfold_gltf)
  gregfold_fuzz_harness(gltf ${gregfold_fuzz_dir}/fuzz_gltf.cpp gltf gregfold::gltf)
  gregfold_fuzz_harness(glb ${gregfold_fuzz_dir}/fuzz_gltf.cpp glb gregfold::gltf)
  if(gregfold_fuzz_libfuzzer)
    target_compile_definitions(gregfold_fuzz_glb PRIVATE GREGFOLD_FUZZ_GLB=1)
  else()
    target_compile_definitions(gregfold_fuzz_replay_glb PRIVATE GREGFOLD_FUZZ_GLB=1)
  endif()
endif()
