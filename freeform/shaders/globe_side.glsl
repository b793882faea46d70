// globe_side.glsl: which hemisphere a globe pass draws, per fragment (include "globe_side").
//
// A globe is drawn back hemisphere first, then its translucent body, then the front; each pass
// keeps only the pixels of its own side. The facing value (globe.glsl) is known at a run's ends
// and linear along its chord, so a run crossing the horizon is split exactly where its facing
// passes zero, the front pass keeping facing >= 0 and the back pass the rest (nothing twice).
//
// Strokes keep their width in pixels up to the horizon, so a band along it would reach past
// the silhouette: every pass is clipped to the disk (the box filter of the circle's signed
// distance, as the body's edge), which is where the sphere is.
//
// Inputs:
//   u_side           uniform int    [enum]   1: the front hemisphere, 0: the back one
//   u_center_px      uniform vec2   [px]     GL pixel of the globe's centre (globe.glsl)
//   u_radius_px      uniform float  [px]     radius of the silhouette
//   u_shade          uniform float  [ratio]  how much darker the front is at the horizon than
//                                   at its centre (0: flat)
//   u_facing_max     uniform float  [ratio]  the facing value at the centre (1 − 1/D)
//   (frag_px() of view.glsl: include "view" with #define FRAGMENT first)
// Outputs (functions):
//   globe_hidden(f)  bool   [bool]   whether a pixel of facing f belongs to the other pass
//   globe_rim()      float  [coverage 0..1]  the pixel's share inside the silhouette
//   globe_lit(c, f)  vec4   [premultiplied rgba 0..1]  colour c lit at facing f: a soft fall
//                             of the light toward the horizon, sqrt of the facing (as a Lambert
//                             term seen head on), so the globe reads as round

uniform int u_side;
uniform vec2 u_center_px;
uniform float u_radius_px;

uniform float u_shade;
uniform float u_facing_max;

vec4 globe_lit(vec4 c, float f) {
    float k = 1.0 - u_shade * (1.0 - sqrt(clamp(f / max(u_facing_max, 1e-6), 0.0, 1.0)));
    return vec4(c.rgb * k, c.a);
}

float globe_rim() {
    return clamp(0.5 - (length(frag_px() - u_center_px) - u_radius_px), 0.0, 1.0);
}

bool globe_hidden(float f) {
    return u_side == 1 ? f < 0.0 : f >= 0.0;
}
