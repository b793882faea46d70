// stroke.glsl: per-segment stroke geometry shared by stroke.vert and stroke.frag (include "stroke").
//
// A stroke instance is one segment a → b of a polyline (or a lone segment). Each end is one of
//   END_CAP    an open end, finished with the cap style u_cap (butt, round or square);
//   END_ROUND  a joint drawn round: the segment ends in a half disc, and the max-blend of the
//              coverage buffer unites it with the neighbour's (no double blending);
//   END_MITRE  a mitred joint: the segment's strip runs to the mitre line (through the joint,
//              normal n = unit(d_in + d_out)) and stops there, a hard cut with no anti-aliasing;
//              the neighbour starts on the other side of the same line, so the two pieces tile
//              the mitred band exactly (they overlap by MITRE_EPS px, harmless under max-blend).
// A joint is mitred while the half-width (world units) is at most the instance's a_join value,
// which the CPU sets from the miter limit and the lengths of both segments (0: always round).
//
// Inputs:
//   u_cap            uniform int    [enum]   open-end cap: 0 butt, 1 round, 2 square
// Outputs (definitions):
//   END_CAP, END_ROUND, END_MITRE, CAP_BUTT, CAP_ROUND, CAP_SQUARE   [enum]  constants above
//   AA_PAD           [px]   quad padding beyond the half-width: the coverage ramp reaches 0.5 px
//                           past the edge, and strokes are drawn single-sampled (pixel centres)
//   MITRE_EPS        [px]   overlap of the two halves of a mitred joint

#define END_CAP 0
#define END_ROUND 1
#define END_MITRE 2
#define CAP_BUTT 0
#define CAP_ROUND 1
#define CAP_SQUARE 2
#define AA_PAD 0.501
#define MITRE_EPS 0.01

uniform int u_cap;
