#include "options.h"

#include <algorithm>
#include <cmath>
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

// "A=B,C=D": each pair a file joint and a body joint (checked against the
// file and the body when the garment is placed).
Status set_joint_map(Options& o, const std::string& value) {
    std::size_t at = 0;
    while (at <= value.size()) {
        const std::size_t end = std::min(value.find(',', at), value.size());
        const std::string pair = value.substr(at, end - at);
        const std::size_t eq = pair.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == pair.size()) {
            return usage_error("--joint-map needs FILE_JOINT=BODY_JOINT pairs separated by commas, not '" + pair + "'");
        }
        o.joint_map.emplace_back(pair.substr(0, eq), pair.substr(eq + 1));
        at = end + 1;
    }
    return {};
}

Status set_fit(Options& o, const char* value) {
    float s = 0.0f, x = 0.0f, y = 0.0f, z = 0.0f;
    char extra = 0;
    if (std::sscanf(value, "%f,%f,%f,%f%c", &s, &x, &y, &z, &extra) != 4 || !(s > 0.0f) || !std::isfinite(s) ||
        !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        return usage_error("--fit needs SCALE,X,Y,Z: four finite numbers, SCALE > 0");
    }
    o.fit = true;
    o.fit_scale = s;
    o.fit_offset = {x, y, z};
    return {};
}

// One option that takes a value; `value` is null when the command line ended.
Status set_option(Options& o, const std::string& name, const char* value) {
    const bool known = name == "--keys" || name == "--exit-after" || name == "--out" || name == "--garment" ||
                       name == "--dump-patches" || name == "--frames" || name == "--size" || name == "--write-every" ||
                       name == "--level" || name == "--screenshot" || name == "--joint-map" || name == "--fit" ||
                       name == "--surface" || name == "--strip";
    if (!known) return usage_error("unknown option " + name);
    if (!value) return usage_error(name + " needs a value");
    if (name == "--keys") o.keys = value;
    else if (name == "--out") o.out = value;
    else if (name == "--garment") o.garment = value;
    else if (name == "--dump-patches") o.dump = value;
    else if (name == "--screenshot") o.screenshot = value;
    else if (name == "--joint-map") return set_joint_map(o, value);
    else if (name == "--fit") return set_fit(o, value);
    else if (name == "--strip") o.strip = value;
    else if (name == "--surface") {
        const std::string v = value;
        if (v == "interpolate") o.surface = SurfaceBuild::interpolate;
        else if (v == "limit") o.surface = SurfaceBuild::limit;
        else return usage_error("--surface needs interpolate or limit, not '" + v + "'");
    }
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
        } else if (a == "--write-on-loop") {
            o.write_on_loop = true;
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
                 "          [--level 0|1..64] [--garment FILE.gltf|.glb [PLACEMENT] [SURFACE] [--strip FILE.png]]\n"
                 "          [--trim-heap] [--write-on-loop]\n"
                 "       %s --window [--garment FILE.gltf|.glb [PLACEMENT] [SURFACE]] [--exit-after N] [--validate] [--keys KEYS]\n"
                 "          [--screenshot FILE.png]\n"
                 "       %s --help\n"
                 "\n"
                 "PLACEMENT (an imported garment; by default its skeleton where its joints' names match the body's,\n"
                 "else its bounding box fitted to the upper arm):\n"
                 "  --joint-map FILE_JOINT=BODY_JOINT,...  body joints: torso upper_arm forearm hand\n"
                 "  --fit SCALE,X,Y,Z                      place by p' = SCALE p + (X, Y, Z)\n"
                 "SURFACE (how its patches are built; default: limit where OpenSubdiv is built in, else interpolate):\n"
                 "  --surface limit                        the mesh is a subdivision cage: its Catmull-Clark limit surface\n"
                 "  --surface interpolate                  the mesh is the final surface: patches through its vertices\n"
                 "--strip FILE.png: the garment at 0, 90 and 180 degrees side by side (headless)\n"
                 "\n"
                 "window keys (H shows them in the window too):\n",
                 program, program, program);
    for (const KeyHelp& k : kWindowKeys) std::fprintf(to, "  %-12s %s\n", k.keys, k.action);
    std::fprintf(to, "\n--keys presses one key a frame: a letter or digit, + - and space as themselves,\n"
                     "^ v < > for Up Down Left Right.\n");
}

} // namespace shoulder
