# Gregfold's three libraries, in the order data flows through them:
#   core/    gregfold::core    patches, evaluation, G1 connection, networks, the
#                              garment runtime's steps, the mesh-to-patch builder.
#                              GLM only; never includes Vulkan.
#   gltf/    gregfold::gltf    garment meshes from glTF files (tinygltf).
#   vulkan/  gregfold::vulkan  uploads control cages and draws them with hardware
#                              tessellation into the host's frame.
# Each installs only its own headers (a CMake file set of its include/).

# The headers written in the common subset of C++ and GLSL (the Gregory basis,
# the GPU layout) live beside the shaders that include them; C++ targets reach
# them through this build-only interface.
add_library(gregfold_gpu_headers INTERFACE)
target_include_directories(gregfold_gpu_headers INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaders/include>)

add_subdirectory(core)
if(GREGFOLD_BUILD_GLTF)
  add_subdirectory(gltf)
endif()
if(GREGFOLD_BUILD_VULKAN)
  add_subdirectory(vulkan)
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
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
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
  install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/gregfold)
endif()
