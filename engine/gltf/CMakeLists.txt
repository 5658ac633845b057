# gregfold::gltf: garment meshes from glTF files (adds tinygltf; the core
# stays GLM-only). nlohmann-json is used privately (header-only, build time)
# to check the raw JSON before tinygltf parses it.
find_package(TinyGLTF CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
add_library(gregfold_gltf
  src/accessor.cpp
  src/animation.cpp
  src/glb.cpp
  src/gltf.cpp
  src/json_check.cpp
  src/parse.cpp
  src/scene.cpp
  src/skeleton.cpp
)
target_sources(gregfold_gltf PUBLIC FILE_SET HEADERS BASE_DIRS include FILES include/gregfold/gltf.h)
add_library(gregfold::gltf ALIAS gregfold_gltf)
set_target_properties(gregfold_gltf PROPERTIES
  EXPORT_NAME gltf
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION})
target_link_libraries(gregfold_gltf
  PUBLIC gregfold_core
  PRIVATE TinyGLTF::TinyGLTF $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:gregfold_warnings>)
