find_package(glfw3 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(Threads REQUIRED)
add_executable(shoulder main.cpp frame_writer.cpp options.cpp window.cpp window_garment.cpp overlay.cpp bitmap_font.cpp)
target_link_libraries(shoulder PRIVATE gregfold_headless gregfold::core gregfold::gltf glfw nlohmann_json::nlohmann_json
                      Threads::Threads
                      gregfold_warnings)
target_compile_options(shoulder PRIVATE -Wno-missing-field-initializers)
