#version 330 core
// pattern.vert: one quad per straight run of a strand (instanced, 4 vertices as a triangle strip),
// for the pattern layer's lines (#define BANDS 0) and interlaced bands (#define BANDS 1);
// #define GLOBE 1: the same from unit vectors on the globe, projected (globe_stroke.glsl).
//
// A run is a maximal straight stretch of a strand a → b. Its joints are computed here from the
// run ends and the far ends of the neighbouring runs (prev → a, b → next), the same numbers the
// neighbour uses, so both runs at a joint get the same mitre normal n = unit(d_in + d_out) and
// the same mitre/round decision; pattern.frag splits the joint exactly along the mitre line
// (one run keeps dot(x − J, n) < 0, the other >= 0), so the two halves neither overlap nor
// leave a crack and the layer can be drawn straight onto the target.
// A joint is mitred while (SVG's rule) 1 / cos(φ/2) <= u_miter_limit and the mitre tip reaches
// at most half-way along both runs (hw · tan(φ/2) <= min(len_in, len_out) / 2), else round;
// φ is the turning angle. CPU code that draws the same pattern as vectors (export/vector.py) uses
// the same rule.
//
// Inputs:
//   gl_VertexID        builtin int  [index]  quad corner 0..3 (& 3: with #define COPIES 1 the run
//                                attributes are per vertex, 4 a run, drawn as indexed
//                                triangles, and the instance is a period copy: view.glsl)
//   a_ab               in vec4   [world − anchor]  run start a (xy) and end b (zw)
//   a_nbr              in vec4   [world − anchor]  prev (xy): start of the previous run; next
//                                (zw): end of the next run (ignored at open ends)
//   a_flags            in int    [bits]  1: a is an open end; 2: b is an open end;
//                                4: the cut is present (BANDS); 16 / 32: the open end at a / b
//                                is a seam (a wallpaper's piece runs on in another copy);
//                                fill index << 8 (BANDS)
//   a_k                in vec2   [ratio]  BANDS: the local width factor at a (x) and b (y): the
//                                band's half-width, outline and gap are u_* · k, k varying
//                                linearly along the run (--band-width local; else 1)
//   a_clip0            in vec4   [world − anchor]  BANDS: the cut (one per run: runs.CLIP_SLOTS),
//                                two points o0 (xy), o1 (zw) of the over strand's run through a
//                                crossing where this run is under
//   u_half_width_px    uniform float  [px]   half the line / band width (a band: its world
//                                width, drawn as stroke.glsl's band_widths says)
//   u_outline_px, u_gap_px, u_min_px  uniform float  [px]  BANDS: the outline, gap and outline
//                                minimum (pattern.frag), for band_widths
//   u_fills            uniform vec4[MAX_FILLS]  [premultiplied rgba 0..1]  BANDS: fill colours
//   u_fill_count       uniform int    [count]  BANDS: valid entries of u_fills
//   u_miter_limit      uniform float  [ratio]  mitre length / half-width allowed (>= 1)
//   u_cap              uniform int    [enum]  lines: the open ends' cap, 0 butt, 1 round, 2 square
//                                (stroke.glsl; bands: butt)
//   a_a3, a_b3, a_prev3, a_next3, a_o03, a_o13  in vec3  [unit vector]  GLOBE: in place of
//                                a_ab, a_nbr and a_clip0, points of the unit sphere projected
//                                here (globe_stroke.glsl)
//   u_px_per_world     uniform float  [px per world unit]  the view's scale (view.glsl)
//   u_px_offset        uniform vec2   [px]  GL pixel of the anchor (view.glsl)
//   u_tile_origin, u_tile_size  uniform vec2  [px]  the tile drawn, in the full image (view.glsl)
//   u_rot, u_eye, u_focal_px, u_center_px, u_radius_px  uniform  [rotation, sphere radii, px]
//                                the globe's projection (globe.glsl)
// Lines are vec3s ℓ with ℓ.xy a unit normal, so that with X = (pixel, 1) dot(ℓ, X) is a signed
// distance in pixels.
// Outputs:
//   gl_Position        builtin vec4   [clip]
//   v_t, v_s           flat vec3  [px]   the run's lines: dot(v_t, X) is the position along the
//                                run from a, dot(v_s, X) the signed offset across it
//   v_c0               flat vec3  [px]   BANDS: the over strand's centre line at the cut
//                                (else, and when unused, a line a million pixels away)
//   v_p0, v_p1         flat vec3  [px]   the joint lines at a and b as above (the run keeps
//                                dot(v_p0, X) >= 0 and dot(v_p1, X) < 0); at a cap, lines that
//                                every pixel passes
//   v_ends             flat int   [bits]  1 / 2: a / b is a butt or square cap; 4 / 8: a / b is
//                                round (a round joint or cap); 16: caps are square; 32 / 64:
//                                the cap at a / b is a seam (butt, no outline, SEAM_PX beyond)
//   v_len              flat float [px]   run length
//   v_fill             flat vec4  [premultiplied rgba 0..1]  BANDS: the strand's fill colour
//   v_k                flat vec2  [ratio]  BANDS: a_k; GLOBE: the foreshortening at a and b
//                                (globe_stroke.glsl's globe_width_k), lines and bands
#ifndef BANDS
#define BANDS 0
#endif
#ifndef GLOBE
#define GLOBE 0
#endif
#include "view"
#include "stroke"

#if GLOBE  // the globe: the same runs from unit vectors, projected (globe_stroke.glsl)
#include "globe"
#include "globe_stroke"
#else
in vec4 a_ab;
in vec4 a_nbr;
#endif
in int a_flags;
#if BANDS && !GLOBE
in vec4 a_clip0;
in vec2 a_k;
#endif

uniform float u_half_width_px;
uniform float u_miter_limit;
#if BANDS
uniform float u_outline_px;
uniform float u_gap_px;
uniform float u_min_px;
#ifndef MAX_FILLS
#define MAX_FILLS 64
#endif
uniform vec4 u_fills[MAX_FILLS];
uniform int u_fill_count;
#endif

flat out vec3 v_t;
flat out vec3 v_s;
flat out vec3 v_c0;
#if BANDS
flat out vec4 v_fill;
#endif
#if BANDS || GLOBE
flat out vec2 v_k;
#endif
flat out vec3 v_p0;
flat out vec3 v_p1;
flat out int v_ends;
flat out float v_len;

// Unit vector of v (and its length); (1, 0) for a zero vector.
vec2 unit(vec2 v, out float len) {
    len = length(v);
    return len > 1e-6 ? v / len : vec2(1.0, 0.0);
}

// The joint between incoming direction u (run length lu) and outgoing v (length lv): its
// forward normal and whether it is mitred. Called with the same arguments by both runs.
int joint(vec2 u, vec2 v, float lu, float lv, float hw, out vec2 n) {
    vec2 s = u + v;
    float sl = length(s);
    n = sl > 1e-6 ? s / sl : vec2(-u.y, u.x);  // a full reversal: any normal, drawn round
    float c = clamp(dot(u, v), -1.0, 1.0);
    bool ratio_ok = (1.0 + c) * u_miter_limit * u_miter_limit >= 2.0;
    float tan_half = sqrt(max(1.0 - c, 0.0) / max(1.0 + c, 1e-12));
    bool reach_ok = hw * tan_half <= 0.5 * min(lu, lv);
    return (sl > 1e-6 && ratio_ok && reach_ok) ? END_MITRE : END_ROUND;
}

#if BANDS
// The centre line through o0 (xy) and o1 (zw) of a cut, in pixels; far away when unused.
vec3 cut_line(vec4 o, bool on) {
    vec2 p = world_to_px(o.xy);
    float l;
    vec2 u = unit(world_to_px(o.zw) - p, l);
    vec2 nrm = vec2(-u.y, u.x);
    return on ? vec3(nrm, -dot(nrm, p)) : vec3(0.0, 0.0, 1e6);
}
#endif

// How far along the run (px, from the end, outward) the quad's corner on side sigma (±1) must
// reach at an end of the given mode: at a mitre, to the joint line moved one pixel outward (the
// quad is a trapezoid and wastes no fragments beyond the joint; the fragment shader makes the
// exact split); at a cap or round end, r plus a square cap's extension.
float reach(int mode, vec2 n, vec2 d, vec2 side, float sigma, float r, float ext, float dir) {
    if (mode != END_MITRE) {
        return r + ext;
    }
    return (1.0 + dir * sigma * r * dot(side, n)) / max(dot(d, n), 1e-3);
}

void main() {
    vec2 a = world_to_px(a_ab.xy);
    vec2 b = world_to_px(a_ab.zw);
    float len;
    vec2 d = unit(b - a, len);
#if GLOBE
    vec2 kk = globe_width_k();  // the foreshortening at a and at b (globe_stroke.glsl)
#elif BANDS
    vec2 kk = a_k;  // the local width factor at a and at b (1 for one global width)
#else
    vec2 kk = vec2(1.0);
#endif
#if BANDS || GLOBE
    v_k = kk;
#endif
#if BANDS
    // the half-widths drawn at a and b (band_widths, as pattern.frag)
#if GLOBE  // the look's widths as seen head on, then foreshortened (globe_stroke.glsl)
    float hw0 = band_widths(u_half_width_px, u_outline_px, 0.0, u_min_px).x * kk.x;
    float hw1 = band_widths(u_half_width_px, u_outline_px, 0.0, u_min_px).x * kk.y;
#else
    float hw0 = band_widths(u_half_width_px * kk.x, u_outline_px * kk.x, 0.0, u_min_px).x;
    float hw1 = band_widths(u_half_width_px * kk.y, u_outline_px * kk.y, 0.0, u_min_px).x;
#endif
#else
    float hw0 = u_half_width_px * kk.x;
    float hw1 = u_half_width_px * kk.y;
#endif
    float scale = max(1.0, 0.5 / max(min(hw0, hw1), 1e-6));
    hw0 *= scale;
    hw1 *= scale;
    float hw = max(hw0, hw1);

    vec2 n0 = d;
    vec2 n1 = d;
    int m0 = END_CAP;
    int m1 = END_CAP;
    if ((a_flags & 1) == 0) {
        float lin;
        vec2 din = unit(a - world_to_px(a_nbr.xy), lin);
        m0 = joint(din, d, lin, len, hw0, n0);  // the neighbour has the same width at a
    }
    if ((a_flags & 2) == 0) {
        float lout;
        vec2 dout = unit(world_to_px(a_nbr.zw) - b, lout);
        m1 = joint(d, dout, len, lout, hw1, n1);
    }

    float r = hw + AA_PAD;
    vec2 side = vec2(-d.y, d.x);
    int corner = gl_VertexID & 3;
    float sigma = (corner & 1) == 1 ? 1.0 : -1.0;
    float ext = u_cap == CAP_SQUARE ? hw : 0.0;
    // start: dot(t d + σ r side, n0) = −1  →  t = −(1 + σ r side·n0) / d·n0;
    // end:   dot(t d + σ r side, n1) = +1  →  t = (1 − σ r side·n1) / d·n1 beyond b
    vec2 s0 = vec2(reach(m0, n0, d, side, -1.0, r, ext, 1.0), reach(m0, n0, d, side, 1.0, r, ext, 1.0));
    vec2 s1 = vec2(reach(m1, n1, d, side, -1.0, r, ext, -1.0), reach(m1, n1, d, side, 1.0, r, ext, -1.0));
    // a run shorter than its joints are deep folds the trapezoid: use the bounding rectangle
    if (min(len + s1.x + s0.x, len + s1.y + s0.y) < 0.0) {
        s0 = vec2(max(s0.x, s0.y));
        s1 = vec2(max(s1.x, s1.y));
    }
    float along = corner >= 2 ? len + (sigma > 0.0 ? s1.y : s1.x)
                                   : -(sigma > 0.0 ? s0.y : s0.x);
    gl_Position = px_to_clip(a + d * along + side * (sigma * r));

    // the lines the fragment shader measures the pixel against
    v_t = vec3(d, -dot(d, a));
    v_s = vec3(side, -dot(side, a));
#if BANDS
    v_c0 = cut_line(a_clip0, (a_flags & 4) != 0);
#else
    v_c0 = vec3(0.0, 0.0, 1e6);
#endif
    v_len = len;
    v_p0 = m0 == END_CAP ? vec3(0.0, 0.0, 1.0) : vec3(n0, -dot(n0, a));
    v_p1 = m1 == END_CAP ? vec3(0.0, 0.0, -1.0) : vec3(n1, -dot(n1, b));
    bool round_cap = u_cap == CAP_ROUND;
    // a seam is always butt: the piece in the next copy starts where this one stops
    bool seam0 = m0 == END_CAP && (a_flags & 16) != 0;
    bool seam1 = m1 == END_CAP && (a_flags & 32) != 0;
    int ends = 0;
    if (m0 == END_CAP && (!round_cap || seam0)) ends |= 1;
    if (m1 == END_CAP && (!round_cap || seam1)) ends |= 2;
    if (m0 == END_ROUND || (m0 == END_CAP && round_cap && !seam0)) ends |= 4;
    if (m1 == END_ROUND || (m1 == END_CAP && round_cap && !seam1)) ends |= 8;
    if (u_cap == CAP_SQUARE) ends |= 16;
    if (seam0) ends |= 32;
    if (seam1) ends |= 64;
    v_ends = ends;
#if BANDS
    v_fill = u_fills[clamp(a_flags >> 8, 0, u_fill_count - 1)];
#endif
#if GLOBE
    globe_facing_out();
#endif
}
