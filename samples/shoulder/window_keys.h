// The window mode's keys, listed once: `shoulder --help` prints this table
// and the window's help overlay draws it, so the two cannot disagree with
// the keys on_key (window.cpp) handles.
#pragma once

namespace shoulder {

struct KeyHelp {
    const char* keys;   // as printed: a name, or two joined by '/'
    const char* action;
};

inline constexpr KeyHelp kWindowKeys[] = {
    {"H", "show / hide this help"},
    {"Left drag", "orbit"},
    {"Right drag", "pan"},
    {"Scroll", "zoom"},
    {"Left/Right", "orbit"},
    {"I/K J/L", "pan up / down, left / right"},
    {"R", "reset the view"},
    {"Up/Down", "raise / lower the arm"},
    {"Space", "animate on / off"},
    {"F", "fold on / off"},
    {"1", "cel shading"},
    {"2", "normals view"},
    {"3", "uv view"},
    {"4", "patch id view"},
    {"W", "wireframe"},
    {"C", "control cage"},
    {"O", "ink lines"},
    {"+/-", "tessellation level (0 = adaptive)"},
    {"Esc/Q", "quit"},
};

} // namespace shoulder
