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
//   both long sides and across open ends; its *core* is the band less that outline (cuts show
//   none: the gap there is the over band's business). colour = fill · core + u_outline_color · (band − core).
//   A cut removes, from core and band, everything within hw + gap of the over
//   strand's centre line through the crossing (a straight run meets it once, so the line needs
//   no ends): the cut ends of the under band are parallel to the over band's edges, the gap
//   measured perpendicular to them. The band (not the core) is cut at hw + gap too to show
//   what lies beneath in the gap (u_gap_under), else at hw − o/2 (inside the over band's
//   outline, which hides the step), painting the gap in the outline colour whichever band is
//   drawn first. With local widths (v_k) every width is taken at the pixel's place along the
//   run; the over and under bands meet at a crossing, one point of the field, so their widths
//   there agree to the field's variation over a band width.
//
// Everything is evaluated without branches (a software renderer runs both sides of a branch),
// as distances of the exact pixel centre to flat lines (interpolated values would be cheaper,
// but a software rasteriser's interpolation over a long quad is a pixel off in places, and
// differs between tiles): the distance across the run is
// s = |offset|, or, beyond a round end, the distance to that end; a cap adds the half-plane
// beyond the end; a cut is a max() with the strip about its line. Widths thinner than a pixel
// are drawn a pixel wide and proportionally fainter. A band's widths are first set by
// band_widths (stroke.glsl, render/style/band_widths.py's band_widths_px): with an outline minimum, a
// band under 2 u_min_px + CORE_PX px is widened to that ribbon (up to RIBBON_GROWTH times) or, too
// dense for one, drawn all outline, a line with the crossings' gaps.
//
// Inputs:
//   v_t, v_s           flat vec3  [px]   the run's lines along and across (pattern.vert)
//   v_c0               flat vec3  [px]   the cut's over centre line (pattern.vert)
//   v_p0, v_p1         flat vec3  [px]   the joint lines at a and b (pattern.vert)
//   v_ends             flat int   [bits]  caps, round ends and seams (pattern.vert)
//   v_fill             flat vec4  [premultiplied rgba 0..1]  BANDS: the strand's fill colour
//   v_len              flat float [px]   run length
//   u_half_width_px    uniform float  [px]  half-width
//   u_color            uniform vec4   [premultiplied rgba 0..1]  BANDS 0: line colour
//   u_outline_px       uniform float  [px]  BANDS: outline width on each long side (times v_k)
//   u_min_px           uniform float  [px]  BANDS: the thinnest an outline is drawn (and the
//                                band's widths from it: stroke.glsl's band_widths)
//   u_gap_px           uniform float  [px]  BANDS: the gap (times v_k); a cut is hw + gap
//   u_gap_under        uniform int    [bool]  BANDS: the band is cut at the gap (show what lies
//                                beneath) rather than inside the over band's outline
//   v_k                flat vec2  [ratio]  BANDS: local width factor at the run's ends; GLOBE
//                                (lines too): the foreshortening there (globe_stroke.glsl)
//   u_outline_color    uniform vec4   [premultiplied rgba 0..1]  BANDS: outline colour
//   v_facing           flat vec2  [ratio]  GLOBE: facing at the run's ends (globe_stroke.glsl);
//                                the pass keeps its hemisphere (globe_side.glsl)
//   u_cap              uniform int    [enum]  stroke.glsl's; unused here (the caps come as v_ends)
//   u_px_per_world     uniform float  [px per world unit]  the view's scale (view.glsl)
//   u_px_offset        uniform vec2   [px]  GL pixel of the anchor (view.glsl)
//   u_tile_origin, u_tile_size  uniform vec2  [px]  the tile drawn, in the full image (view.glsl)
//   u_side, u_center_px, u_radius_px, u_shade, u_facing_max  uniform  [enum, px, ratio]  GLOBE:
//                                the pass's hemisphere and the disk (globe_side.glsl)
// Outputs:
//   f_color            out vec4       [premultiplied rgba 0..1]  (COVERAGE: [coverage 0..1])
#ifndef BANDS
#define BANDS 0
#endif
#ifndef COVERAGE
#define COVERAGE 0
#endif
#ifndef GLOBE
#define GLOBE 0
#endif
#define FRAGMENT 1
#include "view"
#include "stroke"
#if GLOBE  // the globe: keep this pass's hemisphere (globe_side.glsl)
#include "globe_side"
flat in vec2 v_facing;
#endif

flat in vec3 v_t;
flat in vec3 v_s;
flat in vec3 v_c0;
flat in vec3 v_p0;
flat in vec3 v_p1;
flat in int v_ends;
flat in float v_len;
#if BANDS || GLOBE
flat in vec2 v_k;
#endif
#if BANDS
flat in vec4 v_fill;
uniform float u_outline_px;
uniform float u_min_px;
uniform float u_gap_px;
uniform int u_gap_under;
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
#if GLOBE
    float g_facing = mix(v_facing.x, v_facing.y, clamp(t / max(v_len, 1e-6), 0.0, 1.0));
    if (globe_hidden(g_facing)) discard;
#endif
#if BANDS || GLOBE
    float kt = mix(v_k.x, v_k.y, clamp(t / max(v_len, 1e-6), 0.0, 1.0));
#else
    float kt = 1.0;
#endif
#if BANDS
    // the widths drawn here (stroke.glsl's band_widths: a ribbon of at least 2 u_min_px +
    // CORE_PX px, widened up to RIBBON_GROWTH, else a line of the outline colour)
#if GLOBE
    // the look's widths as seen head on, then foreshortened (globe_stroke.glsl): a band keeps
    // its proportions toward the horizon and blends to its mean colour there, where the rule
    // applied to the foreshortened widths would turn it into a dark line of the outline colour
    vec3 bw = band_widths(u_half_width_px, u_outline_px, u_gap_px, u_min_px) * kt;
#else
    vec3 bw = band_widths(u_half_width_px * kt, u_outline_px * kt, u_gap_px * kt, u_min_px);
#endif
#else
    vec3 bw = vec3(u_half_width_px * kt, 0.0, 0.0);
#endif
    float scale = max(1.0, 0.5 / max(bw.x, 1e-6));
    float hw = bw.x * scale;
    // beyond a round end: the distance to that end
    float r0 = (v_ends & 4) != 0 ? -t : 0.0;
    float r1 = (v_ends & 8) != 0 ? t - v_len : 0.0;
    float s = length(vec2(max(max(r0, r1), 0.0), dot(v_s, X)));
    // beyond a butt or square cap: outside. A seam's cap reaches SEAM_PX beyond the end, and
    // so does the next copy's piece from the other side: every pixel is then wholly covered by
    // one of the two (two complementary partial coverages blended "over" would let a quarter
    // of what lies beneath show through, a tick across the band at every seam)
    float ext = (v_ends & 16) != 0 ? hw : 0.0;
    float ext0 = (v_ends & 32) != 0 ? SEAM_PX : ext;
    float ext1 = (v_ends & 64) != 0 ? SEAM_PX : ext;
    float cap0 = (v_ends & 1) != 0 ? -t - ext0 : -1e9;
    float cap1 = (v_ends & 2) != 0 ? t - v_len - ext1 : -1e9;
    float cap = max(cap0, cap1);
    float sd = max(s - hw, cap);
#if BANDS
    // the outline: its width here (band_widths: at least u_min_px, at most the half-band)
    float o = bw.y * scale;
    // the core's cut: the gap beyond the over band, narrowed by sin β at a crossing at angle β
    // (|dot| of the run's direction and the over line's normal), so that at a shallow crossing,
    // where the gap runs along the over band for 2w / sin β, it stays a thin line: its area is
    // that of a right-angled crossing's gap
    float sin_b = abs(dot(v_t.xy, v_c0.xy));
    float cut = hw + bw.z * scale * sin_b;
    float cut_band = u_gap_under != 0 ? cut : (o > 0.0 ? hw - 0.5 * o : hw);
    // the core: the band less the outline on the long sides and across an open end (a strand
    // that ends is closed by its outline); at a cut the core is cut square where the band is
    // across the band the core's coverage is the pixel's overlap with the strip |offset| < c
    // (exact for the box filter, also when c is under a pixel: an outline as wide as the
    // half-band leaves no core at all, where clamp(0.5 − (s − c)) would leave half)
    float c = max(hw - o, 0.0);
    float across = clamp(min(c, s + 0.5) - max(-c, s - 0.5), 0.0, 1.0);
    float dcut = abs(dot(v_c0, X));
    sd = max(sd, cut_band - dcut);
    // the outline closes an open end, not a seam: the strand runs on there
    float cap_core = max(cap0 + ((v_ends & 32) != 0 ? 0.0 : o), cap1 + ((v_ends & 64) != 0 ? 0.0 : o));
    float sd_ends = max(cap_core, cut - dcut);
    float cov = clamp(0.5 - sd, 0.0, 1.0);
    float cov_core = min(min(across, clamp(0.5 - sd_ends, 0.0, 1.0)), cov);
    f_color = (v_fill * cov_core + u_outline_color * (cov - cov_core)) / scale;
#elif COVERAGE
    f_color = vec4(clamp(0.5 - sd, 0.0, 1.0) / scale);
#else
    f_color = u_color * (clamp(0.5 - sd, 0.0, 1.0) / scale);
#endif
#if GLOBE
    f_color = globe_lit(f_color, g_facing) * globe_rim();
#endif
    if (f_color.a <= 0.0) discard;
}
