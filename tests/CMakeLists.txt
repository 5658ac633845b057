find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(gregfold_core_tests
  test_connect.cpp
  test_evaluate.cpp
  test_measure.cpp
  test_network.cpp
  test_network_json.cpp
  test_patch.cpp
)
target_link_libraries(gregfold_core_tests PRIVATE gregfold::core gregfold_warnings GTest::gtest_main)
gtest_discover_tests(gregfold_core_tests DISCOVERY_TIMEOUT 60)
