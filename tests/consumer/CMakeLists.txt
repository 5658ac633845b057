# A separate project that uses Gregfold the way an engine would: either the
# installed package (find_package, every component asked for by name) or the
# source tree (add_subdirectory); it links all three libraries.
cmake_minimum_required(VERSION 3.25)
project(GregfoldConsumer LANGUAGES CXX)

if(GREGFOLD_SOURCE_DIR)
  add_subdirectory(${GREGFOLD_SOURCE_DIR} gregfold)
else()
  find_package(Gregfold 0.1 CONFIG REQUIRED COMPONENTS core gltf vulkan)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gregfold::core gregfold::gltf gregfold::vulkan)
if(Gregfold_VERSION)
  # The installed version.h must be the version the package says it is.
  target_compile_definitions(consumer PRIVATE GREGFOLD_PACKAGE_VERSION="${Gregfold_VERSION}")
endif()
