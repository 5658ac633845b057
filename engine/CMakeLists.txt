# gregfold::core: the CPU core. GLM is its only public dependency; it never
# includes Vulkan. nlohmann-json is used privately (header-only, build time).
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

add_library(gregfold_core
  src/connect.cpp
  src/evaluate.cpp
  src/fold.cpp
  src/garment_builder.cpp
  src/measure.cpp
  src/network.cpp
  src/network_fold.cpp
  src/network_json.cpp
  src/patch.cpp
  src/result.cpp
  src/skinning.cpp
  src/sleeve.cpp
)
add_library(gregfold::core ALIAS gregfold_core)
set_target_properties(gregfold_core PROPERTIES
  EXPORT_NAME core
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION})
target_compile_features(gregfold_core PUBLIC cxx_std_20)
target_include_directories(gregfold_core
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gregfold_core
  PUBLIC glm::glm
  PRIVATE
    $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
    $<BUILD_INTERFACE:gregfold_warnings>)

# gregfold::vulkan: uploads control cages and draws them with hardware
# tessellation into the host's frame. Shaders are compiled to SPIR-V at build
# time and embedded, so a linking engine needs no files at run time.
if(GREGFOLD_BUILD_VULKAN)
  find_package(Vulkan REQUIRED)
  find_program(GREGFOLD_GLSLANG_VALIDATOR glslangValidator REQUIRED)
  set(shader_dir ${PROJECT_SOURCE_DIR}/shaders)
  set(spv_dir ${CMAKE_CURRENT_BINARY_DIR}/spv)
  file(MAKE_DIRECTORY ${spv_dir})
  set(shader_includes ${shader_dir}/gregfold_push.glsl ${CMAKE_CURRENT_SOURCE_DIR}/src/gregory_basis.h)
  set(spv_headers)
  # gregfold_embed_shader(<source in shaders/> <output name> [glslang flags...])
  function(gregfold_embed_shader source name)
    string(REPLACE "." "_" var "gf_spv_${name}")
    set(out ${spv_dir}/${name}.spv.h)
    add_custom_command(OUTPUT ${out}
      COMMAND ${GREGFOLD_GLSLANG_VALIDATOR} -V --target-env vulkan1.3 ${ARGN}
              -I${shader_dir} -I${CMAKE_CURRENT_SOURCE_DIR}/src --vn ${var} -o ${out} ${shader_dir}/${source}
      DEPENDS ${shader_dir}/${source} ${shader_includes}
      COMMENT "glslang: ${source} -> ${name}.spv.h"
      VERBATIM)
    set(spv_headers ${spv_headers} ${out} PARENT_SCOPE)
  endfunction()
  gregfold_embed_shader(gregory.vert gregory.vert)
  gregfold_embed_shader(gregory.tesc gregory.tesc)
  gregfold_embed_shader(gregory.tese gregory.tese)
  gregfold_embed_shader(gregory.tese gregory_capture.tese -DGF_CAPTURE)
  gregfold_embed_shader(gregory.tese gregory_outline.tese -DGF_OUTLINE)
  gregfold_embed_shader(gregory.frag gregory.frag)
  gregfold_embed_shader(cage.vert cage.vert)
  gregfold_embed_shader(cage.frag cage.frag)

  add_library(gregfold_vulkan
    src/vulkan/patch_buffer.cpp
    src/vulkan/renderer.cpp
    src/vulkan/vk_util.cpp
    ${spv_headers})
  add_library(gregfold::vulkan ALIAS gregfold_vulkan)
  set_target_properties(gregfold_vulkan PROPERTIES
    EXPORT_NAME vulkan
    POSITION_INDEPENDENT_CODE ON
    VERSION ${PROJECT_VERSION})
  target_include_directories(gregfold_vulkan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${spv_dir})
  # Vulkan structs are written `VkFooCreateInfo info{VK_STRUCTURE_TYPE_...};`,
  # which value-initialises the rest on purpose.
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(gregfold_vulkan PRIVATE -Wno-missing-field-initializers)
  endif()
  target_link_libraries(gregfold_vulkan
    PUBLIC gregfold_core Vulkan::Vulkan
    PRIVATE $<BUILD_INTERFACE:gregfold_warnings>)
endif()

# gregfold::gltf: garment meshes from glTF files (adds tinygltf; the core
# stays GLM-only).
if(GREGFOLD_BUILD_GLTF)
  find_package(TinyGLTF CONFIG REQUIRED)
  add_library(gregfold_gltf src/gltf.cpp)
  add_library(gregfold::gltf ALIAS gregfold_gltf)
  set_target_properties(gregfold_gltf PROPERTIES EXPORT_NAME gltf POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION})
  target_link_libraries(gregfold_gltf PUBLIC gregfold_core PRIVATE TinyGLTF::TinyGLTF $<BUILD_INTERFACE:gregfold_warnings>)
endif()

if(GREGFOLD_INSTALL)
  include(CMakePackageConfigHelpers)
  set(install_targets gregfold_core)
  if(GREGFOLD_BUILD_VULKAN)
    list(APPEND install_targets gregfold_vulkan)
  endif()
  if(GREGFOLD_BUILD_GLTF)
    list(APPEND install_targets gregfold_gltf)
  endif()
  set(GREGFOLD_WITH_GLTF ${GREGFOLD_BUILD_GLTF})
  set(GREGFOLD_WITH_VULKAN ${GREGFOLD_BUILD_VULKAN})
  install(TARGETS ${install_targets} EXPORT GregfoldTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/gregfold DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT GregfoldTargets
    NAMESPACE gregfold::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Gregfold)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/GregfoldConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/GregfoldConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Gregfold)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/GregfoldConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES
    ${CMAKE_CURRENT_BINARY_DIR}/GregfoldConfig.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/GregfoldConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Gregfold)
endif()
