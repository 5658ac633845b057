# The host used by tests, benchmarks and samples (not for engines): device
# (headless, or for a window), buffers and images, the offscreen target, PNG
# I/O, the camera, and the host's own mesh drawing.
set(spv_dir ${CMAKE_CURRENT_BINARY_DIR}/spv)
file(MAKE_DIRECTORY ${spv_dir})
set(host_spv)
foreach(shader mesh.vert mesh.frag stroke.vert stroke.frag)
  string(REPLACE "." "_" var "gf_spv_${shader}")
  set(out ${spv_dir}/${shader}.spv.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${GREGFOLD_GLSLANG_VALIDATOR} -V --target-env vulkan1.3 --vn ${var}
            -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${shader}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${shader}
    COMMENT "glslang: ${shader}"
    VERBATIM)
  list(APPEND host_spv ${out})
endforeach()

add_library(gregfold_headless STATIC
  camera.cpp device.cpp image_io.cpp mesh_renderer.cpp render_target.cpp resources.cpp shapes.cpp ${host_spv})
target_include_directories(gregfold_headless PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${spv_dir})
# The host calls Vulkan directly, so it links the loader (gregfold::vulkan
# does not) and hands the library vkGetInstanceProcAddr.
find_package(Vulkan REQUIRED)
target_link_libraries(gregfold_headless PUBLIC gregfold::vulkan Vulkan::Vulkan PRIVATE gregfold_warnings)
target_compile_options(gregfold_headless PRIVATE -Wno-missing-field-initializers)
