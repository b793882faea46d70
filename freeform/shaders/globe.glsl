// globe.glsl: the unit sphere → pixel projection of the globe programs (include "globe").
//
// The globe's points reach the GPU as unit vectors (float32, world coordinates on the unit
// sphere); turning, zooming or moving the eye changes these uniforms (and which runs each
// hemisphere's pass is sent: render/globe_cull.py), not the coordinates. View coordinates q = u_rot · p have x right,
// y up and z toward the eye, which sits at (0, 0, u_eye) (perspective) or at infinity
// (u_eye = 0: orthographic, the SVG's projection). A point projects to
//   px = u_center_px + u_focal_px · q.xy / (u_eye − q.z)    (perspective)
//   px = u_center_px + u_focal_px · q.xy                    (orthographic)
// With u_focal_px = R · sqrt(D² − 1) (render/globe.py) the silhouette is a circle of radius
// R pixels. A unit point faces the eye when n·v = p·(E − p) = D q.z − 1 > 0; the facing
// value below is that divided by D (q.z − 1/D; orthographic: q.z), positive on the front
// hemisphere, zero on the horizon.
//
// Inputs:
//   u_rot            uniform mat3   [rotation]  world → view
//   u_eye            uniform float  [sphere radii]  eye distance from the centre (> 1), 0: orthographic
//   u_focal_px       uniform float  [px]  focal length (see above)
//   u_center_px      uniform vec2   [px]  GL pixel (full image) of the globe's centre
// Outputs (functions):
//   globe_px(p)      vec2   [px]     unit vector → full-image GL pixel
//   globe_facing(p)  float  [ratio]  > 0 on the visible hemisphere, 0 on the horizon

uniform mat3 u_rot;
uniform float u_eye;
uniform float u_focal_px;
uniform vec2 u_center_px;

vec2 globe_px(vec3 p) {
    vec3 q = u_rot * p;
    float s = u_eye > 0.0 ? u_focal_px / (u_eye - q.z) : u_focal_px;
    return u_center_px + s * q.xy;
}

float globe_facing(vec3 p) {
    vec3 q = u_rot * p;
    return u_eye > 0.0 ? q.z - 1.0 / u_eye : q.z;
}
