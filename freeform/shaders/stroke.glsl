// stroke.glsl: definitions shared by the stroke programs pattern.vert and pattern.frag
// (include "stroke").
//
// A stroke instance is one straight run a → b of a strand. Each end is one of
//   END_CAP    an open end, finished with the cap style u_cap (butt, round or square);
//   END_ROUND  a joint drawn round: the run ends in a half disc, cut exactly on the joint's
//              mitre line (the neighbour keeps the other side);
//   END_MITRE  a mitred joint: the run's strip runs to the mitre line (through the joint,
//              normal n = unit(d_in + d_out)) and stops there; the neighbour starts on the other
//              side of the same line, so the two pieces tile the mitred band exactly.
//
// Inputs:
//   u_cap            uniform int    [enum]   open-end cap: 0 butt, 1 round, 2 square
// Outputs (definitions):
//   END_CAP, END_ROUND, END_MITRE, CAP_BUTT, CAP_ROUND, CAP_SQUARE   [enum]  constants above
//   AA_PAD           [px]   quad padding beyond the half-width: the coverage ramp reaches 0.5 px
//                           past the edge, and strokes are drawn single-sampled (pixel centres)
//   RIBBON_GROWTH    [ratio] how much wider than its world width a band may be drawn to stay a
//                           ribbon (render/style/band_widths.py, checked equal by a test)
//   CORE_PX          [px]   the least core of a ribbon (render/style/band_widths.py)
//   SEAM_PX          [px]   how far a seam's butt end reaches past the seam (pattern.frag): the
//                           two pieces meeting there overlap by 2 SEAM_PX, so that every pixel
//                           is wholly covered by one of them
//   band_widths(H, O, G, m) -> vec3(hw, o, gap)  [px]  a band's widths as drawn from its world
//                           half-width H, outline O and gap G in px and the outline minimum m:
//                           render/style/band_widths.py's band_widths_px, where the rule is explained
//                           (a ribbon of 2m + CORE_PX px, widened up to RIBBON_GROWTH; else a
//                           line)

#define END_CAP 0
#define END_ROUND 1
#define END_MITRE 2
#define CAP_BUTT 0
#define CAP_ROUND 1
#define CAP_SQUARE 2
#define AA_PAD 0.501
#define RIBBON_GROWTH 2.0
#define CORE_PX 2.0
#define SEAM_PX 0.5

uniform int u_cap;

vec3 band_widths(float H, float O, float G, float m) {
    float ribbon = 2.0 * m + CORE_PX;
    float w2 = 0.5 * ribbon;
    vec3 world = vec3(H, min(O, H), G);
    vec3 wide = vec3(H, min(max(O, m), H), G);
    vec3 grown = vec3(w2, O >= H ? w2 : m, G * w2 / max(H, 1e-6));
    float wl = max(H, 0.5 * m);
    vec3 line = vec3(wl, wl, G);
    vec3 r = 2.0 * H >= ribbon ? wide : (2.0 * H * RIBBON_GROWTH >= ribbon ? grown : line);
    return (m <= 0.0 || O <= 0.0) ? world : r;
}
