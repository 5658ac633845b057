# gregfold::vulkan: uploads control cages and draws them with hardware
# tessellation into the host's frame. The shaders (top-level shaders/) are
# compiled to SPIR-V at build time and embedded, so a linking engine needs no
# files at run time.
#
# It needs the Vulkan headers only, not the loader: it calls Vulkan through
# the entry points it loads from the host's vkGetInstanceProcAddr
# (src/vk_functions.h). The headers' own package is preferred; FindVulkan
# (which also wants the loader) is the fallback where it is not installed.
find_package(VulkanHeaders CONFIG QUIET)
if(NOT TARGET Vulkan::Headers)
  find_package(Vulkan REQUIRED)
endif()
find_program(GREGFOLD_GLSLANG_VALIDATOR glslangValidator REQUIRED)
set(shader_dir ${PROJECT_SOURCE_DIR}/shaders)
set(spv_dir ${CMAKE_CURRENT_BINARY_DIR}/spv)
file(MAKE_DIRECTORY ${spv_dir})
file(GLOB shader_includes CONFIGURE_DEPENDS ${shader_dir}/*.glsl ${shader_dir}/include/gregfold/gpu/*.h
     ${shader_dir}/include/gregfold/gpu/*.glsl)
set(spv_headers)
# gregfold_embed_shader(<source in shaders/> <output name> [glslang flags...])
function(gregfold_embed_shader source name)
  string(REPLACE "." "_" var "gf_spv_${name}")
  set(out ${spv_dir}/${name}.spv.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${GREGFOLD_GLSLANG_VALIDATOR} -V --target-env vulkan1.3 ${ARGN}
            -I${shader_dir} -I${shader_dir}/include --vn ${var} -o ${out} ${shader_dir}/${source}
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
# SPIR-V 1.5 for the compute shader: glslang's 1.6 (vulkan1.3) declares the
# workgroup size with LocalSizeId, which needs the maintenance4 feature.
gregfold_embed_shader(gregory_evaluate.comp gregory_evaluate.comp --target-env vulkan1.2)

add_library(gregfold_vulkan
  src/evaluator.cpp
  src/patch_buffer.cpp
  src/renderer.cpp
  src/vk_functions.cpp
  src/vk_util.cpp
  ${spv_headers})
# Its headers, and the C++/GLSL headers its shaders share with it (the GPU
# layout, the Gregory basis) with the GLSL interface of its tessellation
# evaluation stage (interface.glsl): a host composing its own shaders
# includes them (shaders/README.md#a-hosts-own-material).
file(GLOB vulkan_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/gregfold/vulkan/*.h)
file(GLOB gpu_headers CONFIGURE_DEPENDS ${shader_dir}/include/gregfold/gpu/*.h ${shader_dir}/include/gregfold/gpu/*.glsl)
target_sources(gregfold_vulkan PUBLIC FILE_SET HEADERS BASE_DIRS include ${shader_dir}/include
  FILES ${vulkan_headers} ${gpu_headers})
add_library(gregfold::vulkan ALIAS gregfold_vulkan)
set_target_properties(gregfold_vulkan PROPERTIES
  EXPORT_NAME vulkan
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION})
target_include_directories(gregfold_vulkan PRIVATE src ${spv_dir})
# No global vk* declarations: a call that bypasses the loaded table does not compile.
target_compile_definitions(gregfold_vulkan PRIVATE VK_NO_PROTOTYPES)
# Vulkan structs are written `VkFooCreateInfo info{VK_STRUCTURE_TYPE_...};`,
# which value-initialises the rest on purpose.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(gregfold_vulkan PRIVATE -Wno-missing-field-initializers)
endif()
target_link_libraries(gregfold_vulkan
  PUBLIC gregfold_core Vulkan::Headers
  PRIVATE $<BUILD_INTERFACE:gregfold_warnings>)

# Shared builds export only what the headers mark GREGFOLD_VULKAN_API.
gregfold_export_api(gregfold_vulkan vulkan) # cmake/GregfoldExportApi.cmake

# The library's own shader sources, for a host that composes its own stages
# from them (share/gregfold/shaders/; they include gregfold/gpu/*, installed
# with the headers above).
if(GREGFOLD_INSTALL)
  include(GNUInstallDirs)
  file(GLOB shader_sources CONFIGURE_DEPENDS ${shader_dir}/*.vert ${shader_dir}/*.tesc ${shader_dir}/*.tese
       ${shader_dir}/*.frag ${shader_dir}/*.comp ${shader_dir}/README.md)
  install(FILES ${shader_sources} DESTINATION ${CMAKE_INSTALL_DATADIR}/gregfold/shaders)
endif()
