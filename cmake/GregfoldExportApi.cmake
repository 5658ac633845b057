# gregfold_export_api(<target> <name>): the library's export macro
# GREGFOLD_<NAME>_API in gregfold/<name>_export.h (generated into the build
# tree, installed with the headers), hidden visibility for everything else,
# so that a shared build exports its API only: the private dependencies'
# symbols (nlohmann-json, tinygltf) and the detail namespaces stay inside.
# A static build defines GREGFOLD_<NAME>_STATIC_DEFINE for its consumers, so
# the macro is empty there.
include(GenerateExportHeader)
function(gregfold_export_api target name)
  string(TOUPPER ${name} upper)
  set(header ${CMAKE_CURRENT_BINARY_DIR}/include/gregfold/${name}_export.h)
  generate_export_header(${target} BASE_NAME ${target} EXPORT_MACRO_NAME GREGFOLD_${upper}_API
    EXPORT_FILE_NAME ${header})
  set_target_properties(${target} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    target_compile_definitions(${target} PUBLIC GREGFOLD_${upper}_STATIC_DEFINE)
  elseif(type STREQUAL "SHARED_LIBRARY" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
    # GCC exports target_clones functions (IFUNCs) whatever their visibility.
    target_link_options(${target} PRIVATE "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/hide_detail.map")
    set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/hide_detail.map)
  endif()
  target_sources(${target} PUBLIC FILE_SET HEADERS BASE_DIRS ${CMAKE_CURRENT_BINARY_DIR}/include FILES ${header})
endfunction()
