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
  src/limit_surface.cpp
  src/parse.cpp
  src/scene.cpp
  src/skeleton.cpp
)
target_sources(gregfold_gltf PUBLIC FILE_SET HEADERS BASE_DIRS include FILES include/gregfold/gltf.h
  include/gregfold/limit_surface.h)
add_library(gregfold::gltf ALIAS gregfold_gltf)
set_target_properties(gregfold_gltf PROPERTIES
  EXPORT_NAME gltf
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION})
target_link_libraries(gregfold_gltf
  PUBLIC gregfold_core
  PRIVATE TinyGLTF::TinyGLTF $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:gregfold_warnings>)

# Shared builds export only what the headers mark GREGFOLD_GLTF_API.
gregfold_export_api(gregfold_gltf gltf) # cmake/GregfoldExportApi.cmake

# The Catmull-Clark limit surface (gregfold/limit_surface.h) is built on
# OpenSubdiv's Far (Debian libosd-dev). Its OpenSubdivConfig.cmake names a
# static library the package does not ship, so the header and libosdCPU are
# found directly. With GREGFOLD_WITH_OPENSUBDIV off, or OpenSubdiv missing,
# the header is still installed and build_limit_surface returns
# ErrorCode::unsupported (limit_surface_available() is false). A consumer of
# the installed gregfold::gltf needs nothing more in a shared build; a static
# one links the libosdCPU found here (an absolute path in the exported
# targets). In the build tree, targets linking gregfold::gltf also get
# OpenSubdiv and GREGFOLD_HAVE_OPENSUBDIV=1 (the tests and benchmarks compare
# with it).
find_path(GREGFOLD_OSD_INCLUDE_DIR opensubdiv/far/patchTableFactory.h)
find_library(GREGFOLD_OSD_CPU_LIBRARY osdCPU)
set(gregfold_osd_found OFF)
if(GREGFOLD_OSD_INCLUDE_DIR AND GREGFOLD_OSD_CPU_LIBRARY)
  set(gregfold_osd_found ON)
endif()
option(GREGFOLD_WITH_OPENSUBDIV "Build the limit-surface builder on OpenSubdiv (libosd-dev)" ${gregfold_osd_found})
if(GREGFOLD_WITH_OPENSUBDIV AND gregfold_osd_found)
  target_include_directories(gregfold_gltf SYSTEM PRIVATE ${GREGFOLD_OSD_INCLUDE_DIR})
  target_link_libraries(gregfold_gltf PRIVATE ${GREGFOLD_OSD_CPU_LIBRARY})
  target_compile_definitions(gregfold_gltf PRIVATE GREGFOLD_HAVE_OPENSUBDIV=1)
  target_include_directories(gregfold_gltf SYSTEM INTERFACE $<BUILD_INTERFACE:${GREGFOLD_OSD_INCLUDE_DIR}>)
  target_link_libraries(gregfold_gltf INTERFACE $<BUILD_INTERFACE:${GREGFOLD_OSD_CPU_LIBRARY}>)
  target_compile_definitions(gregfold_gltf INTERFACE $<BUILD_INTERFACE:GREGFOLD_HAVE_OPENSUBDIV=1>)
  message(STATUS "Gregfold: the limit-surface builder uses OpenSubdiv (${GREGFOLD_OSD_CPU_LIBRARY})")
  set(GREGFOLD_GLTF_LIMIT_SURFACE ON PARENT_SCOPE) # for the package config (cmake/GregfoldConfig.cmake.in)
else()
  set(GREGFOLD_GLTF_LIMIT_SURFACE OFF PARENT_SCOPE)
endif()
if(GREGFOLD_WITH_OPENSUBDIV AND NOT gregfold_osd_found)
  message(STATUS "Gregfold: OpenSubdiv not found (libosd-dev); build_limit_surface returns ErrorCode::unsupported")
endif()
