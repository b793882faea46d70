// globe.glsl: the unit sphere → pixel projection of the globe programs (include "globe").
//
// The globe's points reach the GPU as unit vectors (float32, world coordinates on the unit
// sphere); turning, zooming or moving the eye changes these uniforms (and which runs each
// hemisphere's pass is sent: render/globe/cull.py), not the coordinates. View coordinates q = u_rot · p have x right,
// y up and z toward the eye, which sits at (0, 0, u_eye) (perspective) or at infinity
// (u_eye = 0: orthographic, the SVG's projection). A point projects to
//   px = u_center_px + u_focal_px · q.xy / (u_eye − q.z)    (perspective)
//   px = u_center_px + u_focal_px · q.xy                    (orthographic)
// With u_focal_px = R · sqrt(D² − 1) (render/globe/view.py) the silhouette is a circle of radius
// R pixels. A unit point faces the eye when n·v = p·(E − p) = D q.z − 1 > 0; the facing
// value below is that divided by D (q.z − 1/D; orthographic: q.z), positive on the front
// hemisphere, zero on the horizon.
//
// Inputs:
//   u_rot            uniform mat3   [rotation]  world → view
//   u_eye            uniform float  [sphere radii]  eye distance from the centre (> 1), 0: orthographic
//   u_focal_px       uniform float  [px]  focal length (see above)
//   u_center_px      uniform vec2   [px]  GL pixel (full image) of the globe's centre
//   u_radius_px      uniform float  [px]  radius of the silhouette (globe_k's unit)
// Outputs (functions):
//   globe_px(p)      vec2   [px]     unit vector → full-image GL pixel
//   globe_facing(p)  float  [ratio]  > 0 on the visible hemisphere, 0 on the horizon
//   globe_k(p)       float  [ratio]  the foreshortening of a stroke's width at p (below)

uniform mat3 u_rot;
uniform float u_eye;
uniform float u_focal_px;
uniform vec2 u_center_px;
uniform float u_radius_px;

vec2 globe_px(vec3 p) {
    vec3 q = u_rot * p;
    float s = u_eye > 0.0 ? u_focal_px / (u_eye - q.z) : u_focal_px;
    return u_center_px + s * q.xy;
}

float globe_facing(vec3 p) {
    vec3 q = u_rot * p;
    return u_eye > 0.0 ? q.z - 1.0 / u_eye : q.z;
}

// The foreshortening of a stroke's width at unit vector p: the square root of the projection's
// area scale there, in units of u_radius_px (the px per sphere radius the look's widths are
// given in). A surface element dA at distance Z = D − q.z along the axis, whose normal p makes
// the angle α with the ray to the eye at distance r, covers f² cos α r / Z³ dA pixels, and
// cos α = (D q.z − 1) / r, so the area scale is f² (D q.z − 1) / Z³ (orthographic: f² q.z).
// It is 1 for a direction of the point alone, so that both runs at a joint, of different
// directions, agree on the width there; the exact width across a stroke would depend on its
// direction (between the radial and the tangential scale of the projection). It is
// (D + 1) / (D − 1) to the ½, 1.29, at the centre of a view from 4 radii (the true scale of the
// pattern there) and falls to 0 at the horizon, so the rim keeps the ink of the rest of the
// globe instead of piling its strokes up into a dark ring. The back hemisphere, seen through
// the body, is foreshortened alike (|cos α|).
float globe_k(vec3 p) {
    vec3 q = u_rot * p;
    if (u_eye > 0.0) {
        float z = u_eye - q.z;
        return u_focal_px * sqrt(abs(u_eye * q.z - 1.0) / (z * z * z)) / u_radius_px;
    }
    return sqrt(abs(q.z));
}

