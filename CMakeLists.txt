cmake_minimum_required(VERSION 3.25)
project(Gregfold VERSION 0.1.0 DESCRIPTION "Gregory-patch garments with anime folds" LANGUAGES CXX)

option(GREGFOLD_BUILD_TESTS "Build Gregfold's tests" ${PROJECT_IS_TOP_LEVEL})
option(GREGFOLD_BUILD_SAMPLES "Build Gregfold's samples" ${PROJECT_IS_TOP_LEVEL})
option(GREGFOLD_BUILD_BENCHMARKS "Build Gregfold's benchmarks (needs Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(GREGFOLD_BUILD_VULKAN "Build gregfold::vulkan (needs the Vulkan headers and glslang; its host, tests and samples also the loader)" ON)
option(GREGFOLD_BUILD_GLTF "Build gregfold::gltf (needs tinygltf)" ON)
option(GREGFOLD_INSTALL "Generate Gregfold's install rules" ${PROJECT_IS_TOP_LEVEL})

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
# compile_commands.json for clang-tidy (the function-size test) and editors.
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

# Warnings for Gregfold's own targets only, linked privately.
add_library(gregfold_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(gregfold_warnings INTERFACE -Wall -Wextra -Wpedantic)
endif()

add_subdirectory(engine)

# The host (host/) plays the engine for samples, tests and benchmarks: it owns
# the instance, device, targets and frame the library borrows. Not installed.
if(GREGFOLD_BUILD_VULKAN AND (GREGFOLD_BUILD_SAMPLES OR GREGFOLD_BUILD_TESTS OR GREGFOLD_BUILD_BENCHMARKS))
  add_subdirectory(host)
endif()

if(GREGFOLD_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()

if(GREGFOLD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(GREGFOLD_BUILD_BENCHMARKS)
  add_subdirectory(tests/benchmarks)
endif()
