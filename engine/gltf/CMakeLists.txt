# gregfold::gltf: garment meshes from glTF files (adds tinygltf; the core
# stays GLM-only).
find_package(TinyGLTF CONFIG REQUIRED)
add_library(gregfold_gltf src/gltf.cpp)
target_sources(gregfold_gltf PUBLIC FILE_SET HEADERS BASE_DIRS include FILES include/gregfold/gltf.h)
add_library(gregfold::gltf ALIAS gregfold_gltf)
set_target_properties(gregfold_gltf PROPERTIES
  EXPORT_NAME gltf
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION})
target_link_libraries(gregfold_gltf
  PUBLIC gregfold_core
  PRIVATE TinyGLTF::TinyGLTF $<BUILD_INTERFACE:gregfold_warnings>)
