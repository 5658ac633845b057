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

include(${PROJECT_SOURCE_DIR}/cmake/GregfoldExportApi.cmake)
add_subdirectory(core)
if(GREGFOLD_BUILD_GLTF)
  add_subdirectory(gltf)
endif()
if(GREGFOLD_BUILD_VULKAN)
  add_subdirectory(vulkan)
endif()

# The shared libraries' soname: ABI compatibility follows semantic
# versioning, so it is the major version from 1.0 on and major.minor before
# (where a minor version may break the ABI, as the package's
# SameMinorVersion check says); VERSION stays the full version.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(GREGFOLD_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(GREGFOLD_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
foreach(lib gregfold_core gregfold_gltf gregfold_vulkan)
  if(TARGET ${lib})
    set_target_properties(${lib} PROPERTIES SOVERSION ${GREGFOLD_SOVERSION})
  endif()
endforeach()

if(GREGFOLD_INSTALL)
  include(CMakePackageConfigHelpers)
  # One export set a component (cmake/GregfoldConfig.cmake.in loads those
  # asked for, and only their dependencies).
  set(GREGFOLD_INSTALLED_COMPONENTS core)
  if(GREGFOLD_BUILD_GLTF)
    list(APPEND GREGFOLD_INSTALLED_COMPONENTS gltf)
  endif()
  if(GREGFOLD_BUILD_VULKAN)
    list(APPEND GREGFOLD_INSTALLED_COMPONENTS vulkan)
  endif()
  foreach(component IN LISTS GREGFOLD_INSTALLED_COMPONENTS)
    string(SUBSTRING ${component} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${component} 1 -1 rest)
    install(TARGETS gregfold_${component} EXPORT Gregfold${first}${rest}Targets
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
      RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
      FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    install(EXPORT Gregfold${first}${rest}Targets
      NAMESPACE gregfold::
      DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Gregfold)
  endforeach()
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
