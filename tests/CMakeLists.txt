find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(gregfold_core_tests
  test_body.cpp
  test_connect.cpp
  test_evaluate.cpp
  test_fair_build.cpp
  test_fold.cpp
  test_fold_on_body.cpp
  test_garment.cpp
  test_garment_builder.cpp
  test_garment_uvs.cpp
  test_measure.cpp
  test_network.cpp
  test_network_json.cpp
  test_network_fold.cpp
  test_patch.cpp
  test_result.cpp
  test_sleeve.cpp
)
target_link_libraries(gregfold_core_tests PRIVATE gregfold::core gregfold_warnings GTest::gtest_main)
gtest_discover_tests(gregfold_core_tests DISCOVERY_TIMEOUT 60)

# The installed package and the source tree are consumable by a separate
# project; a library switched off installs none of its headers.
foreach(mode install subdirectory without_vulkan without_gltf)
  if(mode MATCHES "^without_")
    set(name Package.InstallsNoHeaderOfAMissingLibrary_${mode})
  else()
    set(name Package.ConsumableBy_${mode})
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_${mode}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 600)
endforeach()
set_tests_properties(Package.InstallsNoHeaderOfAMissingLibrary_without_vulkan PROPERTIES
  FIXTURES_SETUP gregfold_install_without_vulkan)
# find_package(Gregfold COMPONENTS ...) fails, naming the component, for one
# Gregfold does not have and for one the install was built without.
add_test(NAME Package.UnknownComponentFailsToFind
  COMMAND ${CMAKE_COMMAND} -DMODE=unknown_component -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_unknown_component -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.cmake)
add_test(NAME Package.ComponentNotBuiltFailsToFind
  COMMAND ${CMAKE_COMMAND} -DMODE=component_not_built -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/package_without_vulkan/prefix
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_component_not_built -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.cmake)
set_tests_properties(Package.ComponentNotBuiltFailsToFind PROPERTIES FIXTURES_REQUIRED gregfold_install_without_vulkan)
# A shared build's soname is SOVERSION (engine/CMakeLists.txt), not the full version.
find_program(GREGFOLD_READELF readelf)
get_target_property(core_soversion gregfold_core SOVERSION)
if(GREGFOLD_READELF)
  add_test(NAME Package.SharedLibrarySonameIsTheAbiVersion
    COMMAND ${CMAKE_COMMAND} -DMODE=shared_soname -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
            -DSOVERSION=${core_soversion} -DREADELF=${GREGFOLD_READELF}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_shared_soname -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.cmake)
  set_tests_properties(Package.SharedLibrarySonameIsTheAbiVersion PROPERTIES TIMEOUT 900)
  # The three built shared export only their API (export macros, hidden
  # visibility): the consumer links them and runs, no private dependency leaks.
  add_test(NAME Package.SharedLibrariesExportOnlyTheirApi
    COMMAND ${CMAKE_COMMAND} -DMODE=shared_exports -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DREADELF=${GREGFOLD_READELF}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_shared_exports -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.cmake)
  set_tests_properties(Package.SharedLibrariesExportOnlyTheirApi PROPERTIES TIMEOUT 1500)
endif()

# The demo runs and its connected seam is G1 (< 0.01 degrees).
if(TARGET gregfold-g1-demo)
  add_test(NAME Samples.G1DemoRuns
    COMMAND gregfold-g1-demo --out ${CMAKE_CURRENT_BINARY_DIR}/g1_demo_out)
  set_tests_properties(Samples.G1DemoRuns PROPERTIES
    PASS_REGULAR_EXPRESSION "connect_all \\(docs/g1-connection.md\\): +seam G1 error +0\\.00")
endif()

# The headers shared by C++ and GLSL compile as GLSL: the Gregory basis (the
# TES includes it) and the GPU layout (every shader includes it; its C++ side's
# static_asserts hold whenever gregfold::vulkan builds).
find_program(GREGFOLD_GLSLANG glslangValidator)
if(GREGFOLD_GLSLANG)
  add_test(NAME Shaders.GregoryBasisCompilesAsGlsl
    COMMAND ${GREGFOLD_GLSLANG} -V --target-env vulkan1.3 -I${PROJECT_SOURCE_DIR}/shaders/include
            ${CMAKE_CURRENT_SOURCE_DIR}/glsl/gregory_basis.comp -o ${CMAKE_CURRENT_BINARY_DIR}/gregory_basis.comp.spv)
  add_test(NAME Shaders.GpuLayoutCompilesAsGlsl
    COMMAND ${GREGFOLD_GLSLANG} -V --target-env vulkan1.3 -I${PROJECT_SOURCE_DIR}/shaders/include
            ${CMAKE_CURRENT_SOURCE_DIR}/glsl/gpu_layout.frag -o ${CMAKE_CURRENT_BINARY_DIR}/gpu_layout.frag.spv)
else()
  message(STATUS "Gregfold: glslangValidator not found (glslang-tools); the GLSL check of the basis is skipped")
endif()

# Every citation of docs/ in the code resolves to a document and heading, and
# nothing cites a specification outside the repository.
add_test(NAME Docs.EveryCitationResolves
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_citations.cmake)

# Every function in engine/, host/ and samples/ is at most 120 lines (needs
# clang-tidy and the compile commands the top level exports).
find_program(GREGFOLD_CLANG_TIDY NAMES clang-tidy clang-tidy-14)
if(GREGFOLD_CLANG_TIDY AND CMAKE_EXPORT_COMPILE_COMMANDS)
  add_test(NAME Style.NoFunctionOver120Lines
    COMMAND ${CMAKE_COMMAND} -DCLANG_TIDY=${GREGFOLD_CLANG_TIDY} -DBUILD_DIR=${PROJECT_BINARY_DIR}
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DLIMIT=120 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_function_size.cmake)
  set_tests_properties(Style.NoFunctionOver120Lines PROPERTIES TIMEOUT 600)
else()
  message(STATUS "Gregfold: clang-tidy not found (clang-tidy); the function-size check is skipped")
endif()

# Vulkan layer tests, headless, validation on. Lavapipe is forced when it is
# installed: the goldens are lavapipe's pictures (it is deterministic).
if(GREGFOLD_BUILD_VULKAN)
  add_executable(gregfold_vulkan_tests vulkan/test_renderer.cpp vulkan/test_golden.cpp vulkan/test_function_loading.cpp
    vulkan/test_patch_buffer.cpp)
  target_link_libraries(gregfold_vulkan_tests PRIVATE gregfold_headless gregfold_warnings GTest::gtest_main)
  target_compile_options(gregfold_vulkan_tests PRIVATE -Wno-missing-field-initializers)
  # The compute path (test_evaluator.cpp) draws its mesh with a vertex
  # shader of its own in front of the library's fragment shader, compiled
  # again here from shaders/, so its picture compares with the TES path's.
  set(evaluator_spv)
  # glslang writes into this folder but does not make it.
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/spv)
  file(GLOB evaluator_shader_includes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl
       ${PROJECT_SOURCE_DIR}/shaders/include/gregfold/gpu/*.h ${PROJECT_SOURCE_DIR}/shaders/include/gregfold/gpu/*.glsl)
  foreach(shader ${CMAKE_CURRENT_SOURCE_DIR}/vulkan/evaluated_mesh.vert ${PROJECT_SOURCE_DIR}/shaders/gregory.frag)
    get_filename_component(shader_name ${shader} NAME)
    string(REPLACE "." "_" var "gf_spv_test_${shader_name}")
    set(out ${CMAKE_CURRENT_BINARY_DIR}/spv/test_${shader_name}.spv.h)
    add_custom_command(OUTPUT ${out}
      COMMAND ${GREGFOLD_GLSLANG_VALIDATOR} -V --target-env vulkan1.3 -I${PROJECT_SOURCE_DIR}/shaders
              -I${PROJECT_SOURCE_DIR}/shaders/include --vn ${var} -o ${out} ${shader}
      DEPENDS ${shader} ${evaluator_shader_includes}
      VERBATIM)
    list(APPEND evaluator_spv ${out})
  endforeach()
  target_sources(gregfold_vulkan_tests PRIVATE vulkan/test_evaluator.cpp ${evaluator_spv})
  target_include_directories(gregfold_vulkan_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/spv)
  # Host materials (Golden.HostMaterialCheckerFromGarmentUvs, MotionVectors.*),
  # compiled as a host compiles its shaders: against the installed interface
  # (shaders/include/gregfold/gpu/), embedded as SPIR-V words.
  file(GLOB gpu_interface_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/include/gregfold/gpu/*)
  foreach(material checker motion)
    set(material_spv ${CMAKE_CURRENT_BINARY_DIR}/spv/test_${material}.frag.spv.h)
    add_custom_command(OUTPUT ${material_spv}
      COMMAND ${GREGFOLD_GLSLANG_VALIDATOR} -V --target-env vulkan1.3 -I${PROJECT_SOURCE_DIR}/shaders/include
              --vn gf_spv_test_${material}_frag -o ${material_spv} ${CMAKE_CURRENT_SOURCE_DIR}/glsl/${material}.frag
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/glsl/${material}.frag ${gpu_interface_files}
      VERBATIM)
    target_sources(gregfold_vulkan_tests PRIVATE ${material_spv})
  endforeach()
  target_compile_definitions(gregfold_vulkan_tests PRIVATE
    GREGFOLD_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
    GREGFOLD_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/vulkan_output")
  set(vulkan_env "XDG_RUNTIME_DIR=/tmp")
  if(EXISTS /usr/share/vulkan/icd.d/lvp_icd.x86_64.json)
    list(APPEND vulkan_env "VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
  endif()
  if(TARGET gregfold_gltf)
    target_link_libraries(gregfold_vulkan_tests PRIVATE gregfold::gltf)
    target_compile_definitions(gregfold_vulkan_tests PRIVATE GREGFOLD_HAVE_GLTF=1
      GREGFOLD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  endif()
  gtest_discover_tests(gregfold_vulkan_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${vulkan_env}" TIMEOUT 600)
  # The layer calls no global vk* symbol (it loads its own entry points), so
  # an engine using volk or its own loader can link it.
  if(GREGFOLD_READELF)
    add_test(NAME Vulkan.LibraryReferencesNoLoaderSymbol
      COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:gregfold_vulkan> -DREADELF=${GREGFOLD_READELF}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_vulkan_symbols.cmake)
  endif()
endif()

# An engine loading Vulkan through volk (Debian: libvulkan-volk-dev): its own
# binary, built with VK_NO_PROTOTYPES and volk.c, not linked to the loader.
find_path(GREGFOLD_VOLK_INCLUDE_DIR volk.h)
if(GREGFOLD_BUILD_VULKAN AND GREGFOLD_VOLK_INCLUDE_DIR AND EXISTS ${GREGFOLD_VOLK_INCLUDE_DIR}/volk.c)
  enable_language(C)
  add_executable(gregfold_volk_tests vulkan/test_volk.cpp ${GREGFOLD_VOLK_INCLUDE_DIR}/volk.c)
  target_include_directories(gregfold_volk_tests PRIVATE ${GREGFOLD_VOLK_INCLUDE_DIR})
  target_compile_definitions(gregfold_volk_tests PRIVATE VK_NO_PROTOTYPES)
  target_compile_options(gregfold_volk_tests PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wno-missing-field-initializers>)
  set_source_files_properties(${GREGFOLD_VOLK_INCLUDE_DIR}/volk.c PROPERTIES COMPILE_OPTIONS -w) # not our code
  target_link_libraries(gregfold_volk_tests PRIVATE gregfold::vulkan gregfold_warnings GTest::gtest_main ${CMAKE_DL_LIBS})
  gtest_discover_tests(gregfold_volk_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${vulkan_env}" TIMEOUT 300)
  if(GREGFOLD_READELF)
    add_test(NAME Volk.TestBinaryDoesNotNeedTheVulkanLoader COMMAND ${GREGFOLD_READELF} -d $<TARGET_FILE:gregfold_volk_tests>)
    set_tests_properties(Volk.TestBinaryDoesNotNeedTheVulkanLoader PROPERTIES
      PASS_REGULAR_EXPRESSION "\\(NEEDED\\)" FAIL_REGULAR_EXPRESSION "libvulkan")
  endif()
else()
  message(STATUS "Gregfold: volk.h/volk.c not found (libvulkan-volk-dev); the volk test is skipped")
endif()

# With no Vulkan driver at all the tests say so clearly instead of crashing.
if(GREGFOLD_BUILD_VULKAN)
  add_test(NAME Vulkan.NoDeviceGivesAClearMessage
    COMMAND gregfold_vulkan_tests --gtest_filter=Renderer.BadSettingsAreErrorsNotCrashes)
  set_tests_properties(Vulkan.NoDeviceGivesAClearMessage PROPERTIES
    ENVIRONMENT "XDG_RUNTIME_DIR=/tmp;VK_DRIVER_FILES=/nonexistent/gregfold_no_driver.json;VK_ICD_FILENAMES=/nonexistent/gregfold_no_driver.json"
    PASS_REGULAR_EXPRESSION "no Vulkan device: (no Vulkan driver|no Vulkan 1.3 device)")
endif()


# The shoulder sample runs headless, writes its pictures and its patch dumps,
# and each dumped network has the JSON format of network_json.h.
if(TARGET shoulder)
  add_test(NAME Samples.ShoulderRunsHeadless
    COMMAND ${CMAKE_COMMAND} -E env ${vulkan_env}
            $<TARGET_FILE:shoulder> --frames 4 --size 160x100
            --out ${CMAKE_CURRENT_BINARY_DIR}/shoulder_out --dump-patches ${CMAKE_CURRENT_BINARY_DIR}/shoulder_out/patches)
  set_tests_properties(Samples.ShoulderRunsHeadless PROPERTIES
    PASS_REGULAR_EXPRESSION "over the motion: max G1 error 0\\.00")
  add_test(NAME Samples.ShoulderDumpsAreNetworkJson
    COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_BINARY_DIR}/shoulder_out -P ${CMAKE_CURRENT_SOURCE_DIR}/check_shoulder_output.cmake)
  set_tests_properties(Samples.ShoulderDumpsAreNetworkJson PROPERTIES DEPENDS Samples.ShoulderRunsHeadless)
  # With a garment imported from glTF, its fold seam painted with _FOLD.
  add_test(NAME Samples.ShoulderWearsAnImportedGarment
    COMMAND ${CMAKE_COMMAND} -E env ${vulkan_env}
            $<TARGET_FILE:shoulder> --frames 6 --size 160x100 --garment ${PROJECT_SOURCE_DIR}/samples/shoulder/sleeve.gltf
            --out ${CMAKE_CURRENT_BINARY_DIR}/shoulder_garment_out)
  set_tests_properties(Samples.ShoulderWearsAnImportedGarment PROPERTIES
    PASS_REGULAR_EXPRESSION "6 seam edges from _FOLD, 2 skin joints drive the cage.*over the motion: max G1 error 0\\.00")
  # Placement: a grid, the sample's sleeve and a metre-scale copy of it all land on the arm.
  add_test(NAME Samples.ShoulderPutsEveryGarmentOnTheArm
    COMMAND ${CMAKE_COMMAND} -E env ${vulkan_env} ${CMAKE_COMMAND} -DSHOULDER=$<TARGET_FILE:shoulder>
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/shoulder_placement
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_shoulder_garment.cmake)
  # Every glTF fixture worn over the raise: G1, area, penetration and
  # placement under stated bounds, and the painted sleeves fold by their
  # file's driver (fold_sleeve.gltf's 8 mm overhangs only on the limit build's
  # patches, half as long as the vertex build's).
  set(limit_build OFF)
  if(GREGFOLD_WITH_OPENSUBDIV AND GREGFOLD_OSD_INCLUDE_DIR AND GREGFOLD_OSD_CPU_LIBRARY)
    set(limit_build ON)
  endif()
  add_test(NAME Samples.ShoulderWearsEveryFixtureFoldingWhereMarked
    COMMAND ${CMAKE_COMMAND} -E env ${vulkan_env} ${CMAKE_COMMAND} -DSHOULDER=$<TARGET_FILE:shoulder>
            -DDATA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data -DOUT=${CMAKE_CURRENT_BINARY_DIR}/shoulder_fixtures
            -DLIMIT_BUILD=${limit_build} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_shoulder_fixtures.cmake)
  set_tests_properties(Samples.ShoulderWearsEveryFixtureFoldingWhereMarked PROPERTIES TIMEOUT 900)
  add_test(NAME Samples.ShoulderJointMapNamingNoJointIsAnError
    COMMAND ${CMAKE_COMMAND} -E env ${vulkan_env} $<TARGET_FILE:shoulder> --frames 2 --size 160x100
            --garment ${PROJECT_SOURCE_DIR}/samples/shoulder/sleeve.gltf --joint-map clavicle=upper_arm
            --out ${CMAKE_CURRENT_BINARY_DIR}/shoulder_joint_map)
  # A picture the writer thread cannot write fails the run, naming the file.
  add_test(NAME Samples.ShoulderReportsAPictureItCannotWrite
    COMMAND ${CMAKE_COMMAND} -E env ${vulkan_env} $<TARGET_FILE:shoulder> --frames 2 --size 160x100 --out /dev/null/shoulder)
  set_tests_properties(Samples.ShoulderReportsAPictureItCannotWrite PROPERTIES
    PASS_REGULAR_EXPRESSION "picture\\(s\\) not written: /dev/null/shoulder/frames/frame_000.png: cannot write PNG")
  set_tests_properties(Samples.ShoulderJointMapNamingNoJointIsAnError PROPERTIES
    PASS_REGULAR_EXPRESSION "sleeve.gltf: --joint-map: the skin has no joint 'clavicle' \\(its joints: torso, upper_arm\\)")
  # The window's overlay text and status line, on the CPU.
  add_executable(gregfold_shoulder_overlay_tests test_shoulder_overlay.cpp
    ${PROJECT_SOURCE_DIR}/samples/shoulder/bitmap_font.cpp ${PROJECT_SOURCE_DIR}/samples/shoulder/overlay.cpp)
  target_include_directories(gregfold_shoulder_overlay_tests PRIVATE ${PROJECT_SOURCE_DIR}/samples/shoulder)
  target_link_libraries(gregfold_shoulder_overlay_tests PRIVATE gregfold_headless gregfold_warnings GTest::gtest_main)
  gtest_discover_tests(gregfold_shoulder_overlay_tests DISCOVERY_TIMEOUT 60)
  # --help: exit 0, the usage and every window key on stdout.
  add_test(NAME Samples.ShoulderHelpExitsZeroAndListsEveryKey
    COMMAND ${CMAKE_COMMAND} -DSHOULDER=$<TARGET_FILE:shoulder> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_shoulder_help.cmake)
  # The window mode, presenting through a swapchain to a virtual X server,
  # validation on (any message fails it), every toggle pressed once.
  find_program(GREGFOLD_XVFB_RUN xvfb-run)
  if(GREGFOLD_XVFB_RUN)
    add_test(NAME Samples.ShoulderWindowUnderXvfb
      COMMAND ${CMAKE_COMMAND} -E env ${vulkan_env}
              ${GREGFOLD_XVFB_RUN} -a -s "-screen 0 1280x720x24" $<TARGET_FILE:shoulder> --window --exit-after 20 --validate
              --keys "WCO++--")
    set_tests_properties(Samples.ShoulderWindowUnderXvfb PROPERTIES PASS_REGULAR_EXPRESSION "20 frames, closed cleanly"
      FAIL_REGULAR_EXPRESSION "validation" TIMEOUT 300)
    # Every key of --help pressed once, a frame each (window_keys.h; ^ v < >
    # the arrows), Q last: it closes the window at the 22nd of up to 40 frames.
    add_test(NAME Samples.ShoulderWindowTakesEveryKeyUnderXvfb
      COMMAND ${CMAKE_COMMAND} -E env ${vulkan_env}
              ${GREGFOLD_XVFB_RUN} -a -s "-screen 0 1280x720x24" $<TARGET_FILE:shoulder> --window --exit-after 40 --validate
              --keys "H2341WCOF+-<>IKJLR^v Q")
    set_tests_properties(Samples.ShoulderWindowTakesEveryKeyUnderXvfb PROPERTIES
      PASS_REGULAR_EXPRESSION "shoulder --window: 22 frames, closed cleanly" FAIL_REGULAR_EXPRESSION "validation" TIMEOUT 300)
    # --window --garment: the imported garment through the core's runtime, in the window.
    add_test(NAME Samples.ShoulderWindowWearsAnImportedGarmentUnderXvfb
      COMMAND ${CMAKE_COMMAND} -E env ${vulkan_env}
              ${GREGFOLD_XVFB_RUN} -a -s "-screen 0 1280x720x24" $<TARGET_FILE:shoulder> --window --exit-after 8 --validate
              --garment ${PROJECT_SOURCE_DIR}/samples/shoulder/sleeve.gltf)
    set_tests_properties(Samples.ShoulderWindowWearsAnImportedGarmentUnderXvfb PROPERTIES
      PASS_REGULAR_EXPRESSION "sleeve.gltf, 24 patches, 6 seam edges from _FOLD, 2 skin joints drive the cage.*8 frames, closed cleanly"
      FAIL_REGULAR_EXPRESSION "validation" TIMEOUT 300)
    # --screenshot writes the last frame's swapchain image (copied before it is presented).
    add_test(NAME Samples.ShoulderWindowWritesAScreenshotUnderXvfb
      COMMAND ${CMAKE_COMMAND} -E env ${vulkan_env}
              ${GREGFOLD_XVFB_RUN} -a -s "-screen 0 1280x720x24" $<TARGET_FILE:shoulder> --window --exit-after 2 --validate
              --screenshot ${CMAKE_CURRENT_BINARY_DIR}/shoulder_window/screenshot.png)
    set_tests_properties(Samples.ShoulderWindowWritesAScreenshotUnderXvfb PROPERTIES
      PASS_REGULAR_EXPRESSION "wrote [^\n]*shoulder_window/screenshot.png.*2 frames, closed cleanly"
      FAIL_REGULAR_EXPRESSION "validation" TIMEOUT 300)
  else()
    message(STATUS "Gregfold: xvfb-run not found; the window mode test is skipped")
  endif()
endif()

# The host-engine example (its own instance, device and frame loop) runs
# headless with validation and synchronization validation and writes its
# picture; any validation message fails it.
if(TARGET host_engine)
  add_test(NAME Samples.HostEngineRunsHeadless
    COMMAND ${CMAKE_COMMAND} -E env ${vulkan_env} $<TARGET_FILE:host_engine> --validate --frames 3 --size 320x120
            --out ${CMAKE_CURRENT_BINARY_DIR}/host_engine_out)
  set_tests_properties(Samples.HostEngineRunsHeadless PROPERTIES
    PASS_REGULAR_EXPRESSION "3 frames, wrote [^\n]*host_engine_out/host_engine.png.*host_engine: 0 validation messages"
    FAIL_REGULAR_EXPRESSION "validation:|host_engine: [1-9][0-9]* validation messages")
endif()

# Its own binary: it replaces the global operator new to count allocations.
add_executable(gregfold_allocation_tests test_allocations.cpp)
target_link_libraries(gregfold_allocation_tests PRIVATE gregfold::core gregfold_warnings GTest::gtest_main)
gtest_discover_tests(gregfold_allocation_tests DISCOVERY_TIMEOUT 60)
add_executable(gregfold_fold_measure_allocation_tests test_fold_measure_allocations.cpp)
target_link_libraries(gregfold_fold_measure_allocation_tests PRIVATE gregfold::core gregfold_warnings GTest::gtest_main)
gtest_discover_tests(gregfold_fold_measure_allocation_tests DISCOVERY_TIMEOUT 60)

# A host built with GLM's aligned types (GLM_FORCE_DEFAULT_ALIGNED_GENTYPES,
# GLM_FORCE_INTRINSICS) compiles every public header of the libraries built,
# and a Patch it fills has the layout they read: its own binary, since the
# option changes glm::vec3 for the whole translation unit.
set(glm_aligned_includes "")
foreach(lib gregfold_core gregfold_gltf gregfold_vulkan)
  if(TARGET ${lib})
    get_target_property(lib_headers ${lib} HEADER_SET)
    list(FILTER lib_headers INCLUDE REGEX "\\.h$") # C++ headers; GLSL ones (interface.glsl) are not C++
    foreach(header ${lib_headers})
      string(REGEX REPLACE "^.*/include/" "" header ${header})
      string(APPEND glm_aligned_includes "#include <${header}>\n")
    endforeach()
  endif()
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/glm_aligned/public_headers.h CONTENT "${glm_aligned_includes}")
# glm_layout_library.cpp, without the options, gives the layout the libraries read.
add_executable(gregfold_glm_aligned_tests test_glm_aligned.cpp glm_layout_library.cpp)
set_source_files_properties(test_glm_aligned.cpp PROPERTIES
  COMPILE_DEFINITIONS "GLM_FORCE_DEFAULT_ALIGNED_GENTYPES;GLM_FORCE_INTRINSICS")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(gregfold_glm_aligned_tests PRIVATE -Wno-invalid-offsetof)
endif()
target_include_directories(gregfold_glm_aligned_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/glm_aligned)
target_link_libraries(gregfold_glm_aligned_tests PRIVATE gregfold::core gregfold_warnings GTest::gtest_main)
foreach(lib gltf vulkan)
  if(TARGET gregfold_${lib})
    target_link_libraries(gregfold_glm_aligned_tests PRIVATE gregfold::${lib})
  endif()
endforeach()
gtest_discover_tests(gregfold_glm_aligned_tests DISCOVERY_TIMEOUT 60)

# glTF import: its own binary, so CI can also run it under the sanitizers.
if(TARGET gregfold_gltf)
  add_executable(gregfold_gltf_tests test_gltf.cpp gltf/test_gltf_hostile.cpp)
  target_link_libraries(gregfold_gltf_tests PRIVATE gregfold::gltf gregfold_warnings GTest::gtest_main)
  target_sources(gregfold_gltf_tests PRIVATE gltf/test_gltf_animation.cpp gltf/test_gltf_fold_driver.cpp)
  target_compile_definitions(gregfold_gltf_tests PRIVATE GREGFOLD_SAMPLE_SLEEVE="${PROJECT_SOURCE_DIR}/samples/shoulder/sleeve.gltf"
                             GREGFOLD_GLTF_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(gregfold_gltf_tests DISCOVERY_TIMEOUT 60)
  # Quad recovery and the limit surface (checked against OpenSubdiv where the build has it).
  add_executable(gregfold_limit_surface_tests gltf/test_limit_surface.cpp)
  target_link_libraries(gregfold_limit_surface_tests PRIVATE gregfold::gltf gregfold_warnings GTest::gtest_main)
  target_include_directories(gregfold_limit_surface_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(gregfold_limit_surface_tests DISCOVERY_TIMEOUT 60)
  # The fixtures of tests/data by both builds, at rest and posed along their clips (issue 11's surface checks).
  add_executable(gregfold_imported_surface_tests gltf/test_imported_surfaces.cpp)
  target_link_libraries(gregfold_imported_surface_tests PRIVATE gregfold::gltf gregfold_warnings GTest::gtest_main)
  target_include_directories(gregfold_imported_surface_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(gregfold_imported_surface_tests PRIVATE GREGFOLD_GLTF_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(gregfold_imported_surface_tests DISCOVERY_TIMEOUT 60)
  # Posing a skin allocates nothing with a reused scratch (every operator new counted).
  add_executable(gregfold_gltf_allocation_tests gltf/test_gltf_animation_allocations.cpp)
  target_link_libraries(gregfold_gltf_allocation_tests PRIVATE gregfold::gltf gregfold_warnings GTest::gtest_main)
  target_compile_definitions(gregfold_gltf_allocation_tests PRIVATE GREGFOLD_SAMPLE_SLEEVE="${PROJECT_SOURCE_DIR}/samples/shoulder/sleeve.gltf")
  gtest_discover_tests(gregfold_gltf_allocation_tests DISCOVERY_TIMEOUT 60)
  # Every glTF test again (each hostile file is written by its test) in a
  # process limited to 3 GB of address space: each ends, within the timeout,
  # with the error it expects, never a signal or bad_alloc. Not under the
  # sanitizers, whose shadow memory needs more address space than that.
  find_program(GREGFOLD_SH sh)
  if(GREGFOLD_SH AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
    add_test(NAME Gltf.HostileFilesEndInErrorsUnderA3GBAddressSpaceLimit
      COMMAND ${GREGFOLD_SH} -c "ulimit -v 3000000 && exec \"$0\" --gtest_brief=1" $<TARGET_FILE:gregfold_gltf_tests>)
    set_tests_properties(Gltf.HostileFilesEndInErrorsUnderA3GBAddressSpaceLimit PROPERTIES TIMEOUT 60)
  endif()
endif()

# The gregfold-import tool: a summary for a good file, exit 1 and a message for a bad one.
if(TARGET gregfold-import)
  add_test(NAME Tools.ImportWritesNetworkAndSummary
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:gregfold-import> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/curved_grid.gltf
            -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/curved_grid.json -DEXPECT_EXIT=0
            "-DEXPECT_TEXT=patches 12, joined edges 17.*max G1 error over interior edges 0\\.00"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_import_cli.cmake)
  add_test(NAME Tools.ImportOfAMissingFileFailsClearly
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:gregfold-import> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/missing.glb
            -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/missing.json -DEXPECT_EXIT=1 "-DEXPECT_TEXT=missing.glb: no such file"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_import_cli.cmake)
  # Posed along the file's own clip (docs/gltf.md#command-line): the skinned
  # sleeve keeps its area and edge lengths; the _FOLD sleeve with triangles folds.
  set(import_clip -DTOOL=$<TARGET_FILE:gregfold-import> -DEXPECT_EXIT=0 -DFRAMES=9 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_import_cli.cmake)
  add_test(NAME Tools.ImportPosesTheSkinnedSleeveAlongItsClipKeepingAreaAndLengths
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/skinned_sleeve.gltf -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/skinned_sleeve.json
            -DANIMATION=raise_arm -DDUMP_DIR=${CMAKE_CURRENT_BINARY_DIR}/skinned_sleeve_frames "-DEXPECT_TEXT=clip 0 'raise_arm'.*frame 008"
            -DMAX_AREA_DRIFT=1 -DMAX_STRETCH=10 ${import_clip})
  add_test(NAME Tools.ImportFoldsThePaintedAllQuadSleeveByItsFileDriver
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/fold_sleeve_quads.gltf -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/fold_sleeve_quads.json
            -DANIMATION=raise_arm -DDUMP_DIR=${CMAKE_CURRENT_BINARY_DIR}/fold_sleeve_quads_frames
            "-DEXPECT_TEXT=fold: joint 'upper_arm' against 'shoulder'" -DMIN_LAYERED=0 -DMAX_AREA_DRIFT=1 ${import_clip})
  # build_garment splits every face of a mesh with a triangle, and its new
  # vertices carry no _FOLD weight, so the seam survives only in the
  # limit-surface build (which interpolates the weights along painted edges).
  if(GREGFOLD_WITH_OPENSUBDIV AND GREGFOLD_OSD_INCLUDE_DIR AND GREGFOLD_OSD_CPU_LIBRARY)
    add_test(NAME Tools.ImportFoldsThePaintedSleeveWithTrianglesByItsFileDriver
      COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/fold_sleeve.gltf -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/fold_sleeve.json
              -DSURFACE=limit -DANIMATION=0 -DDUMP_DIR=${CMAKE_CURRENT_BINARY_DIR}/fold_sleeve_frames
              "-DEXPECT_TEXT=fold: joint 'upper_arm' against 'shoulder'" -DMIN_LAYERED=0 ${import_clip})
    add_test(NAME Tools.ImportFoldsTheTaperingSleeveOnItsLimitSurface
      COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/fold_sleeve_taper.gltf -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/fold_sleeve_taper_limit.json
              -DSURFACE=limit -DANIMATION=0 -DDUMP_DIR=${CMAKE_CURRENT_BINARY_DIR}/fold_sleeve_taper_limit_frames
              "-DEXPECT_TEXT=fold: joint 'upper_arm' against 'shoulder'" -DMIN_LAYERED=5 -DMAX_AREA_DRIFT=1 ${import_clip})
  endif()
  # The painted sleeve whose triangles sit where it loses columns
  # (docs/gltf.md#fixtures): its quads recovered, the 4 triangles kept, the
  # interpolating build folds it by its file's driver too (11% layered at
  # the clip's end when measured, 2026-12-15).
  add_test(NAME Tools.ImportFoldsTheTaperingSleeveWithTrianglesByItsFileDriver
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/fold_sleeve_taper.gltf -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/fold_sleeve_taper.json
            -DANIMATION=0 -DDUMP_DIR=${CMAKE_CURRENT_BINARY_DIR}/fold_sleeve_taper_frames
            "-DEXPECT_TEXT=fold: joint 'upper_arm' against 'shoulder'" -DMIN_LAYERED=5 -DMAX_AREA_DRIFT=1 ${import_clip})
  add_test(NAME Tools.ImportOfAnUnknownClipNamesTheClipsThereAre
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:gregfold-import> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/skinned_sleeve.gltf
            -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/unknown_clip.json -DANIMATION=wave -DFRAMES=2 -DDUMP_DIR=${CMAKE_CURRENT_BINARY_DIR}/unknown_clip
            -DEXPECT_EXIT=1 "-DEXPECT_TEXT=skinned_sleeve.gltf: no animation named 'wave' moves the skin \\(the clips that do: 0 'raise_arm'\\)"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_import_cli.cmake)
  add_test(NAME Tools.ImportOfAClipIndexOutOfRangeSaysSo
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:gregfold-import> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/skinned_sleeve.gltf
            -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/clip_index.json -DANIMATION=3 -DFRAMES=2 -DDUMP_DIR=${CMAKE_CURRENT_BINARY_DIR}/clip_index
            -DEXPECT_EXIT=1 "-DEXPECT_TEXT=animation index 3 is out of range" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_import_cli.cmake)
  add_test(NAME Tools.ImportOfAClipOnAnUnskinnedMeshSaysThereIsNoSkin
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:gregfold-import> -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/tube.gltf
            -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/tube.json -DANIMATION=0 -DFRAMES=2 -DDUMP_DIR=${CMAKE_CURRENT_BINARY_DIR}/tube_frames
            -DEXPECT_EXIT=1 "-DEXPECT_TEXT=tube.gltf: --animation needs a skinned mesh, and the file has no skin"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_import_cli.cmake)
endif()

# The glTF fixtures in tests/data are what their script writes (docs/gltf.md#fixtures).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME Gltf.FixturesAreWhatTheirScriptWrites COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gltf/make_fixtures.py --check)
endif()

# The fuzz harnesses replayed over their seeds and kept regression inputs
# (tests/fuzz/README.md; the libFuzzer build is tests/fuzz configured on its own).
add_subdirectory(fuzz)
