# host_engine: Gregfold in a frame loop an engine writes itself (its own
# instance, device, targets and meshes; see main.cpp). The engine's shaders
# are compiled to SPIR-V and embedded, as gregfold::vulkan's are; its garment
# material includes Gregfold's GLSL interface (gregfold/gpu/interface.glsl,
# from shaders/include in this tree).
find_package(Vulkan REQUIRED)
set(spv_dir ${CMAKE_CURRENT_BINARY_DIR}/spv)
file(MAKE_DIRECTORY ${spv_dir})
set(host_engine_spv)
foreach(shader mesh.vert mesh.frag garment.frag)
  string(REPLACE "." "_" var "gf_spv_${shader}")
  set(out ${spv_dir}/${shader}.spv.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${GREGFOLD_GLSLANG_VALIDATOR} -V --target-env vulkan1.3 --vn ${var} -I${PROJECT_SOURCE_DIR}/shaders/include
            -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${shader}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${shader} ${CMAKE_CURRENT_SOURCE_DIR}/shadow.glsl
            ${PROJECT_SOURCE_DIR}/shaders/include/gregfold/gpu/interface.glsl
    COMMENT "glslang: host_engine/${shader}"
    VERBATIM)
  list(APPEND host_engine_spv ${out})
endforeach()
add_executable(host_engine main.cpp engine.cpp pipelines.cpp ${host_engine_spv})
target_include_directories(host_engine PRIVATE ${spv_dir})
# gregfold_headless only for write_png (image_io.h); the Vulkan setup is the sample's own.
target_link_libraries(host_engine PRIVATE gregfold::vulkan gregfold::gltf gregfold_headless Vulkan::Vulkan gregfold_warnings)
target_compile_options(host_engine PRIVATE -Wno-missing-field-initializers)
target_compile_definitions(host_engine PRIVATE
  GREGFOLD_HOST_ENGINE_CLOTH="${CMAKE_CURRENT_SOURCE_DIR}/cloth.gltf"
  GREGFOLD_SAMPLE_SLEEVE="${PROJECT_SOURCE_DIR}/samples/shoulder/sleeve.gltf")
