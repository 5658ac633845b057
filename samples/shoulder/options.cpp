#include "options.h"

#include <cstdlib>

#include "window_keys.h"

namespace shoulder {

using gregfold::Error;
using gregfold::ErrorCode;
using gregfold::Status;

namespace {

Error usage_error(const std::string& message) { return Error{ErrorCode::invalid_argument, message}; }

Status set_size(Options& o, const char* value) {
    unsigned w = 0, h = 0;
    if (std::sscanf(value, "%ux%u", &w, &h) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192) {
        return usage_error("--size needs WxH, each from 16 to 8192");
    }
    o.width = w;
    o.height = h;
    return {};
}

// One option that takes a value; `value` is null when the command line ended.
Status set_option(Options& o, const std::string& name, const char* value) {
    const bool known = name == "--keys" || name == "--exit-after" || name == "--out" || name == "--garment" ||
                       name == "--dump-patches" || name == "--frames" || name == "--size" || name == "--write-every" ||
                       name == "--level" || name == "--screenshot";
    if (!known) return usage_error("unknown option " + name);
    if (!value) return usage_error(name + " needs a value");
    if (name == "--keys") o.keys = value;
    else if (name == "--out") o.out = value;
    else if (name == "--garment") o.garment = value;
    else if (name == "--dump-patches") o.dump = value;
    else if (name == "--screenshot") o.screenshot = value;
    else if (name == "--exit-after") {
        if ((o.exit_after = std::atoi(value)) < 1) return usage_error("--exit-after needs N >= 1");
    } else if (name == "--level") {
        o.level = float(std::atof(value));
        if (!(o.level == 0.0f || (o.level >= 1.0f && o.level <= 64.0f))) return usage_error("--level needs 0 or 1..64");
    } else if (name == "--write-every") {
        if ((o.write_every = std::atoi(value)) < 1) return usage_error("--write-every needs N >= 1");
    } else if (name == "--frames") {
        if ((o.frames = std::atoi(value)) < 2 || o.frames > 10000) return usage_error("--frames needs 2 <= N <= 10000");
    } else {
        return set_size(o, value);
    }
    return {};
}

} // namespace

gregfold::Result<Options> parse_args(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            o.help = true;
        } else if (a == "--window") {
            o.window = true;
        } else if (a == "--validate") {
            o.validate = true;
        } else if (a == "--trim-heap") {
            o.keep_heap = false;
        } else {
            const char* value = i + 1 < argc ? argv[++i] : nullptr;
            if (Status s = set_option(o, a, value); !s) return s.error();
        }
    }
    if (!o.screenshot.empty() && o.exit_after == 0) return usage_error("--screenshot needs --exit-after N (its last frame)");
    return o;
}

void print_usage(std::FILE* to, const char* program) {
    std::fprintf(to,
                 "usage: %s [--out DIR] [--frames N>=2] [--size WxH] [--write-every N] [--dump-patches DIR]\n"
                 "          [--level 0|1..64] [--garment FILE.gltf|.glb] [--trim-heap]\n"
                 "       %s --window [--garment FILE.gltf|.glb] [--exit-after N] [--validate] [--keys KEYS]\n"
                 "          [--screenshot FILE.png]\n"
                 "       %s --help\n"
                 "\n"
                 "window keys (H shows them in the window too):\n",
                 program, program, program);
    for (const KeyHelp& k : kWindowKeys) std::fprintf(to, "  %-12s %s\n", k.keys, k.action);
    std::fprintf(to, "\n--keys presses one key a frame: a letter or digit, + - and space as themselves,\n"
                     "^ v < > for Up Down Left Right.\n");
}

} // namespace shoulder
