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

#define END_CAP 0
#define END_ROUND 1
#define END_MITRE 2
#define CAP_BUTT 0
#define CAP_ROUND 1
#define CAP_SQUARE 2
#define AA_PAD 0.501

uniform int u_cap;
