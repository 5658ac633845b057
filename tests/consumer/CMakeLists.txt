# A separate project that uses Gregfold the way an engine would: either the
# installed package (find_package) or the source tree (add_subdirectory).
cmake_minimum_required(VERSION 3.25)
project(GregfoldConsumer LANGUAGES CXX)

if(GREGFOLD_SOURCE_DIR)
  add_subdirectory(${GREGFOLD_SOURCE_DIR} gregfold)
else()
  find_package(Gregfold 0.1 CONFIG REQUIRED)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gregfold::core)
