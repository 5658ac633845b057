add_executable(shoulder main.cpp)
target_link_libraries(shoulder PRIVATE gregfold_headless gregfold::core gregfold_warnings)
