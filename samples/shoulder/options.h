// The shoulder sample's command line: the options of the headless run and of
// the window mode, their parsing, and the usage `--help` prints.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gregfold/result.h>

namespace shoulder {

// How an imported garment's patches are built (--surface).
enum class SurfaceBuild : std::uint8_t {
    automatic,   // the limit surface where the build has OpenSubdiv, else through the vertices
    interpolate, // build_garment: the mesh is the final surface
    limit,       // build_limit_surface: the mesh is a subdivision cage (an error without OpenSubdiv)
};

struct Options {
    bool help = false;   // --help: usage and the window's keys on stdout, exit 0
    bool window = false;
    int exit_after = 0; // window mode: close after this many frames (0: when the user does)
    bool validate = false;
    bool keep_heap = true; // --trim-heap: let glibc return lavapipe's buffers each frame (to measure what keeping saves)
    std::string keys; // window mode: keys to press, one a frame (tests); see window_keys.h and run_window
    std::filesystem::path screenshot; // window mode: the last frame (--exit-after) as PNG
    std::filesystem::path out = "out/shoulder";
    std::filesystem::path dump;
    std::filesystem::path garment; // --garment: a glTF garment instead of the built-in sleeve (both modes)
    // --joint-map FILE_JOINT=BODY_JOINT,...: the garment's skin joints named
    // onto the body's (torso, upper_arm, forearm, hand), before the name rules
    // (window_garment.h).
    std::vector<std::pair<std::string, std::string>> joint_map;
    // --fit SCALE,X,Y,Z: the garment placed by p' = SCALE p + (X, Y, Z)
    // instead of by its skeleton or its bounding box.
    bool fit = false;
    float fit_scale = 1.0f;
    std::array<float, 3> fit_offset{0.0f, 0.0f, 0.0f};
    SurfaceBuild surface = SurfaceBuild::automatic; // --surface interpolate|limit
    // --strip FILE.png: also the garment at 0, 90 and 180 degrees side by
    // side, one camera (a row of the README's sheet of imported garments).
    std::filesystem::path strip;
    int frames = 24;
    int write_every = 1; // --write-every: write every Nth frame's picture (and the last)
    bool write_on_loop = false; // --write-on-loop: encode the frames' PNGs on the render loop (to measure the writer thread)
    float level = 0.0f;  // --level: a fixed tessellation level in [1, 64]; 0, the default, adapts to the screen
    std::uint32_t width = 640, height = 400;
};

// Errors name the option and what it needs; --screenshot without --exit-after is one.
gregfold::Result<Options> parse_args(int argc, char** argv);

// The usage lines and the window's keys.
void print_usage(std::FILE* to, const char* program);

// The window mode (window.cpp).
int run_window(const Options& options);

} // namespace shoulder
