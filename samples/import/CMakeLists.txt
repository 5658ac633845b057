add_executable(gregfold-import main.cpp)
target_link_libraries(gregfold-import PRIVATE gregfold::gltf gregfold_warnings)
