#version 330 core
// pattern.frag: coverage and colour of one strand run, drawn straight onto the target with
// premultiplied "over" blending (ONE, ONE_MINUS_SRC_ALPHA). Coverage is the box filter of the
// shape for edges straight at pixel scale: clamp(0.5 − signed distance, 0, 1), distances in px.
//
// The run's shape is the strip |offset| <= hw along a → b, closed at each end by
//   a cap      the open end of a strand: butt (bands; lines: u_cap butt, round or square);
//   a mitre    the strip runs on to the joint's mitre line;
//   round      a half disc about the joint.
// and, at a joint, cut exactly on the mitre line: this run keeps the side before the line
// (dot(x − J, n) < 0 at its end, >= 0 at its start), the neighbour the rest. Nothing of one
// strand is drawn twice, so a strand composites once even where it is translucent; different
// strands do overlap where they cross (lines) and are composited one after the other.
//
// BANDS 0 (lines): colour = u_color · coverage; with COVERAGE 1 the coverage itself, into the
//   layer's coverage buffer under MAX blending (a translucent layer: composite.frag colours the
//   union once, so that crossing strands do not blend twice).
// BANDS 1 (bands): the band of half-width hw carries an outline of width u_outline_px inside
//   both long sides; its *core* is the band less the outline on the long sides only (so open ends
//   and cuts show no outline). colour = fill · core + u_outline_color · (band − core).
//   A cut removes, from core and band, everything within u_cut_px (= hw + gap) of the over
//   strand's centre line through the crossing (a straight run meets it once, so the line needs
//   no ends): the cut ends of the under band are parallel to the over band's edges, the gap
//   measured perpendicular to them. The band (not
//   the core) is cut at u_cut_band_px instead: = u_cut_px to show what lies beneath in the
//   gap, or a little less than hw (inside the over band's outline, which hides the step) to
//   paint the gap in the outline colour whichever band is drawn first.
//
// Everything is evaluated without branches (a software renderer runs both sides of a branch),
// as distances of the exact pixel centre to flat lines (interpolated values would be cheaper,
// but a software rasteriser's interpolation over a long quad is a pixel off in places, and
// differs between tiles): the distance across the run is
// s = |offset|, or, beyond a round end, the distance to that end; a cap adds the half-plane
// beyond the end; a cut is a max() with the strip about its line. Widths thinner than a pixel
// are drawn a pixel wide and proportionally fainter.
//
// Inputs:
//   v_t, v_s           flat vec3  [px]   the run's lines along and across (pattern.vert)
//   v_c0               flat vec3  [px]   the cut's over centre line (pattern.vert)
//   v_p0, v_p1         flat vec3  [px]   the joint lines at a and b (pattern.vert)
//   v_ends             flat int   [bits]  caps and round ends (pattern.vert)
//   v_fill             flat vec4  [premultiplied rgba 0..1]  BANDS: the strand's fill colour
//   v_len              flat float [px]   run length
//   u_half_width_px    uniform float  [px]  half-width
//   u_color            uniform vec4   [premultiplied rgba 0..1]  BANDS 0: line colour
//   u_outline_px       uniform float  [px]  BANDS: outline width on each long side
//   u_cut_px           uniform float  [px]  BANDS: half-width of a cut (hw + gap)
//   u_cut_band_px      uniform float  [px]  BANDS: half-width of a cut of the band (see above)
//   u_outline_color    uniform vec4   [premultiplied rgba 0..1]  BANDS: outline colour
// Outputs:
//   f_color            out vec4       [premultiplied rgba 0..1]  (COVERAGE: [coverage 0..1])
#ifndef BANDS
#define BANDS 0
#endif
#ifndef COVERAGE
#define COVERAGE 0
#endif
#define FRAGMENT 1
#include "view"

flat in vec3 v_t;
flat in vec3 v_s;
flat in vec3 v_c0;
flat in vec3 v_p0;
flat in vec3 v_p1;
flat in int v_ends;
flat in float v_len;
#if BANDS
flat in vec4 v_fill;
uniform float u_outline_px;
uniform float u_cut_px;
uniform float u_cut_band_px;
uniform vec4 u_outline_color;
#else
uniform vec4 u_color;
#endif
uniform float u_half_width_px;

out vec4 f_color;

void main() {
    vec3 X = vec3(frag_px(), 1.0);
    // the exact split of a joint along its mitre line (round joints too)
    if (dot(v_p0, X) < 0.0 || dot(v_p1, X) >= 0.0) discard;
    float t = dot(v_t, X);
    float scale = max(1.0, 0.5 / max(u_half_width_px, 1e-6));
    float hw = u_half_width_px * scale;
    // beyond a round end: the distance to that end
    float r0 = (v_ends & 4) != 0 ? -t : 0.0;
    float r1 = (v_ends & 8) != 0 ? t - v_len : 0.0;
    float s = length(vec2(max(max(r0, r1), 0.0), dot(v_s, X)));
    // beyond a butt or square cap: outside
    float ext = (v_ends & 16) != 0 ? hw : 0.0;
    float cap = max((v_ends & 1) != 0 ? -t - ext : -1e9, (v_ends & 2) != 0 ? t - v_len - ext : -1e9);
    float sd = max(s - hw, cap);
#if BANDS
    float o = u_outline_px * scale;
    // the core: the band less the outline on the long sides (cut square where the band is)
    float sd_core = max(s - (hw - o), cap);
    float dcut = abs(dot(v_c0, X));
    sd = max(sd, u_cut_band_px * scale - dcut);
    sd_core = max(sd_core, u_cut_px * scale - dcut);
    float cov = clamp(0.5 - sd, 0.0, 1.0);
    float cov_core = min(clamp(0.5 - sd_core, 0.0, 1.0), cov);
    f_color = (v_fill * cov_core + u_outline_color * (cov - cov_core)) / scale;
#elif COVERAGE
    f_color = vec4(clamp(0.5 - sd, 0.0, 1.0) / scale);
#else
    f_color = u_color * (clamp(0.5 - sd, 0.0, 1.0) / scale);
#endif
    if (f_color.a <= 0.0) discard;
}
