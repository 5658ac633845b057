add_executable(gregfold-g1-demo main.cpp)
target_link_libraries(gregfold-g1-demo PRIVATE gregfold::core gregfold_warnings)
