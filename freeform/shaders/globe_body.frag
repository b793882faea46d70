#version 330 core
// globe_body.frag: the globe's body, a disk over the back hemisphere and under the front one
// (drawn on globe_body.vert's square). Translucent, it dims the back hemisphere's pattern
// seen through it; a slightly deeper tone toward the rim gives the disk a little roundness. Coverage of the
// disk's edge is the box filter of its signed distance, as for strokes.
//
// Inputs:
//   u_center_px      uniform vec2   [px]   GL pixel of the globe's centre (globe.glsl)
//   u_radius_px      uniform float  [px]   radius of the silhouette
//   u_body           uniform vec4   [premultiplied rgba 0..1]  body colour at the centre
//   u_rim            uniform vec4   [premultiplied rgba 0..1]  body colour at the rim
//   (view.glsl's tile uniforms)
// Outputs:
//   f_color          out vec4       [premultiplied rgba 0..1]
#define FRAGMENT 1
#include "view"

uniform vec2 u_center_px;
uniform float u_radius_px;
uniform vec4 u_body;
uniform vec4 u_rim;

out vec4 f_color;

void main() {
    float r = length(frag_px() - u_center_px);
    float cov = clamp(0.5 - (r - u_radius_px), 0.0, 1.0);
    float k = clamp(r / max(u_radius_px, 1.0), 0.0, 1.0);
    f_color = mix(u_body, u_rim, k * k * k) * cov;
    if (f_color.a <= 0.0) discard;
}
