#version 330 core
// stroke.frag: coverage of one stroke segment, written to a float coverage buffer with MAX
// blending (so overlapping pieces of one layer unite instead of blending twice); composite.frag
// then colours the layer. Coverage is the box filter of the shape for edges straight at pixel
// scale: clamp(0.5 − signed distance, 0, 1), the signed distance measured in pixels.
//
// BANDS 0 (lines): the shape is the stroke of half-width v_hw.
// BANDS 1: a band of half-width v_hw whose two long sides carry an outline of width
//          u_outline_px inside the band; its core (the fill) is the band shrunk by the outline on
//          the long sides only, so ends and cuts show no outline. The strips v_clip0/1 are removed
//          from band and core (the cut-back of an under-crossing).
//
// Inputs:
//   v_a, v_b          flat vec2  [px]   segment ends (full-image GL pixels)
//   v_d               flat vec2  [unit vector]  segment direction
//   v_len             flat float [px]   segment length
//   v_n0, v_n1        flat vec2  [unit vector]  mitre normals (forward) at start / end
//   v_mode            flat ivec2 [enum]  END_CAP / END_ROUND / END_MITRE per end
//   v_hw              flat float [px]   half-width
//   v_alpha           flat float [0..1] coverage scale (sub-pixel lines)
//   v_clip0, v_clip1  flat vec4  [px (xy), unit vector (zw)]  BANDS: removed strips
//   v_clip_hw         flat vec2  [px]   BANDS: half-widths of the removed strips (<= 0: none)
//   v_fill            flat float [palette index]  BANDS: fill colour index of the strand
//   u_outline_px      uniform float  [px]  BANDS: outline width on each long side
//   u_cut_inset_px    uniform float  [px]  BANDS: the strips cut from the band (not from its
//                                    core) are narrower by this much; = the gap to paint the
//                                    gap in the outline colour, 0 to show what lies beneath
// Outputs:
//   f_cov             out vec4  [coverage 0..1]  r: stroke (band) coverage; BANDS: g: core
//                               coverage, b: fill index + 1 where covered (0 elsewhere)
#ifndef BANDS
#define BANDS 0
#endif
#define FRAGMENT 1
#include "view"
#include "stroke"

flat in vec2 v_a;
flat in vec2 v_b;
flat in vec2 v_d;
flat in float v_len;
flat in vec2 v_n0;
flat in vec2 v_n1;
flat in ivec2 v_mode;
flat in float v_hw;
flat in float v_alpha;
#if BANDS
flat in vec4 v_clip0;
flat in vec4 v_clip1;
flat in vec2 v_clip_hw;
flat in float v_fill;
uniform float u_outline_px;
uniform float u_cut_inset_px;
#endif

out vec4 f_cov;

// Signed distance (px, negative inside) to the stroke of half-width h whose open ends extend by
// ext (square caps). t: position along the segment, s: |offset| across it.
float stroke_sd(float h, float ext, float t, float s, float len, vec2 ax, vec2 bx) {
    float sd = s - h;
    int m0 = v_mode.x;
    int m1 = v_mode.y;
    if (m0 == END_ROUND || (m0 == END_CAP && u_cap == CAP_ROUND)) {
        if (t < 0.0) sd = length(ax) - h;
    } else if (m0 == END_CAP) {
        sd = max(sd, (u_cap == CAP_SQUARE) ? -t - ext : -t);
    }
    if (m1 == END_ROUND || (m1 == END_CAP && u_cap == CAP_ROUND)) {
        if (t > len) sd = length(bx) - h;
    } else if (m1 == END_CAP) {
        sd = max(sd, (u_cap == CAP_SQUARE) ? t - len - ext : t - len);
    }
    return sd;
}

#if BANDS
// Signed distance to the outside of a removed strip (positive inside the strip).
float clip_sd(vec4 clip, float hw, vec2 x) {
    return hw > 0.0 ? hw - abs(dot(x - clip.xy, clip.zw)) : -1e30;
}
#endif

void main() {
    vec2 x = frag_px();
    vec2 ax = x - v_a;
    vec2 bx = x - v_b;
    // Mitred ends: a hard cut on the mitre line; the neighbouring segment draws the other side.
    if (v_mode.x == END_MITRE && dot(ax, v_n0) < -MITRE_EPS) discard;
    if (v_mode.y == END_MITRE && dot(bx, v_n1) > MITRE_EPS) discard;

    float len = v_len;
    vec2 d = v_d;
    float t = dot(ax, d);
    float s = abs(dot(ax, vec2(-d.y, d.x)));

    float sd = stroke_sd(v_hw, v_hw, t, s, len, ax, bx);
#if BANDS
    float core_h = v_hw - u_outline_px;
    float sd_core = core_h > 0.0 ? stroke_sd(core_h, v_hw, t, s, len, ax, bx) : 1e30;
    float cut_core = max(clip_sd(v_clip0, v_clip_hw.x, x), clip_sd(v_clip1, v_clip_hw.y, x));
    float cut_band = max(clip_sd(v_clip0, v_clip_hw.x - u_cut_inset_px, x),
                         clip_sd(v_clip1, v_clip_hw.y - u_cut_inset_px, x));
    sd = max(sd, cut_band);
    sd_core = max(sd_core, cut_core);
    float cov = clamp(0.5 - sd, 0.0, 1.0) * v_alpha;
    float cov_core = clamp(0.5 - sd_core, 0.0, 1.0) * v_alpha;
    f_cov = vec4(cov, cov_core, cov > 0.0 ? v_fill + 1.0 : 0.0, 0.0);
#else
    f_cov = vec4(clamp(0.5 - sd, 0.0, 1.0) * v_alpha, 0.0, 0.0, 0.0);
#endif
}
