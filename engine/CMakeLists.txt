# gregfold::core: the CPU core. GLM is its only public dependency; it never
# includes Vulkan. nlohmann-json is used privately (header-only, build time).
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

add_library(gregfold_core
  src/connect.cpp
  src/evaluate.cpp
  src/measure.cpp
  src/network.cpp
  src/network_json.cpp
  src/patch.cpp
  src/result.cpp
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

if(GREGFOLD_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS gregfold_core EXPORT GregfoldTargets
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
