#version 450
#extension GL_GOOGLE_include_directive : require
// Two-tone cel shading with a rim light, the look of anime cloth; and the
// debug views (normals, uv, patch id), a flat colour for ink lines and the
// cage, and the wireframe's fading lines.
#define GF_GLSL
#include "gregfold/gpu/layout.h"
#include "gregfold/gpu/interface.glsl"

layout(location = 0) out vec4 out_color;

vec3 patch_color(uint id) {
    uint h = id * 2654435761u;
    return vec3(float((h >> 8) & 255u), float((h >> 16) & 255u), float((h >> 24) & 255u)) / 255.0 * 0.8 + 0.2;
}

void main() {
    uint mode = gf_shading_mode(pc.misc.z);
    if (mode == GF_SHADE_FLAT) {
        out_color = vec4(pc.base_color.rgb, 1.0);
        return;
    }
    if (mode == GF_SHADE_WIRE) {
        // Full strength at 8 pixels a segment and more; at 1.5 and less a
        // faint 8% (a pixel there is crossed by three or four edges, which
        // blend over each other: about 30% in all), so a dense level reads
        // as a veil over the cloth, not solid ink.
        out_color = vec4(pc.base_color.rgb, mix(0.08, 1.0, smoothstep(1.5, 8.0, gf_segment_px)));
        return;
    }
    // Cloth is seen from both sides (the inside of a sleeve): light the side facing us.
    vec3 n = normalize(gf_normal);
    if (!gl_FrontFacing) n = -n;
    if (mode == GF_SHADE_NORMALS) {
        out_color = vec4(n * 0.5 + 0.5, 1.0);
        return;
    }
    if (mode == GF_SHADE_UV) {
        out_color = vec4(gf_uv, 0.0, 1.0);
        return;
    }
    if (mode == GF_SHADE_PATCH_ID) {
        out_color = vec4(patch_color(gf_patch), 1.0);
        return;
    }
    vec3 base = pc.base_color.rgb;
    vec3 to_eye = normalize(pc.camera.xyz - gf_world);
    float ndl = dot(n, pc.light.xyz);
    // Hard terminator between the lit tone and a cooler shadow tone. Where
    // n.l changes by more than 0.15 a pixel (ripples a few pixels across,
    // as the folded grid's at the shoulder sample's full-body framing) the
    // terminator moves into the shadow by the excess, so shadows only a
    // pixel or two wide are not drawn: a hard threshold paints them as
    // specks and broken dashes. A smooth body's terminator, changing less,
    // stays where it was (shaders/README.md, "The shadow of fine ripples").
    vec3 shadow = base * vec3(0.55, 0.52, 0.68);
    float fine = max(fwidth(ndl) - 0.15, 0.0);
    vec3 color = ndl > 0.15 - fine ? base : shadow;
    // Rim: a thin bright band where the surface turns away, on the lit side.
    float rim = 1.0 - max(dot(n, to_eye), 0.0);
    bool inked = (pc.misc.z & GF_SHADE_INKED) != 0u;
    if (!inked && rim > 0.72 && ndl > -0.2) color = mix(color, vec3(1.0), 0.45);
    out_color = vec4(color, 1.0);
}
