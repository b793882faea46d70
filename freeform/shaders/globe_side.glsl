// globe_side.glsl: which hemisphere a globe pass draws, per fragment (include "globe_side").
//
// A globe is drawn back hemisphere first, then its translucent body, then the front; each pass
// keeps only the pixels of its own side. The facing value (globe.glsl) is known at a run's ends
// and linear along its chord, so a run crossing the horizon is split exactly where its facing
// passes zero, the front pass keeping facing >= 0 and the back pass the rest (nothing twice).
//
// Inputs:
//   u_side           uniform int    [enum]   1: the front hemisphere, 0: the back one
// Outputs (functions):
//   globe_hidden(f)  bool   [bool]  whether a pixel of facing f belongs to the other pass

uniform int u_side;

bool globe_hidden(float f) {
    return u_side == 1 ? f < 0.0 : f >= 0.0;
}
