#version 330 core
// globe_body.frag: the globe's body, a disk over the back hemisphere and under the front one
// (drawn on globe_body.vert's square). Translucent, it dims the back hemisphere's pattern
// seen through it; a slightly deeper tone toward the rim gives the disk a little roundness.
// Coverage of the disk's edge is the box filter of its signed distance, as for strokes.
//
// The back hemisphere is drawn beforehand at half resolution into its own texture (premultiplied,
// on transparent: render/globe/draw.py), a quarter of the fragments of drawing it in place; it is
// seen only through the body, so this pass puts it under the body itself, sampled bilinearly:
// the upscale softens it a little, as a frosted body would. One "over" of body on back,
//   out = body · cov + (1 − body.a · cov) · back · cov,
// blended over the background by the usual (ONE, ONE_MINUS_SRC_ALPHA), equals drawing the back
// and then the body.
//
// Inputs:
//   u_center_px      uniform vec2   [px]   GL pixel of the globe's centre (globe.glsl)
//   u_radius_px      uniform float  [px]   radius of the silhouette
//   u_body           uniform vec4   [premultiplied rgba 0..1]  body colour at the centre
//   u_rim            uniform vec4   [premultiplied rgba 0..1]  body colour at the rim
//   u_back           uniform sampler2D  [premultiplied rgba 0..1]  the back hemisphere
//   u_back_on        uniform int    [bool]  whether u_back holds one (else it is not sampled)
//   u_back_uv        uniform vec2   [1/px]  full-image pixel → u_back's texture coordinate
//   u_px_per_world   uniform float  [px per world unit]  the view's scale (view.glsl)
//   u_px_offset      uniform vec2   [px]  GL pixel of the anchor (view.glsl)
//   u_tile_origin, u_tile_size  uniform vec2  [px]  the tile drawn, in the full image (view.glsl)
// Outputs:
//   f_color          out vec4       [premultiplied rgba 0..1]
#define FRAGMENT 1
#include "view"

uniform vec2 u_center_px;
uniform float u_radius_px;
uniform vec4 u_body;
uniform vec4 u_rim;
uniform sampler2D u_back;
uniform int u_back_on;
uniform vec2 u_back_uv;

out vec4 f_color;

void main() {
    vec2 px = frag_px();
    float r = length(px - u_center_px);
    float cov = clamp(0.5 - (r - u_radius_px), 0.0, 1.0);
    float k = clamp(r / max(u_radius_px, 1.0), 0.0, 1.0);
    vec4 body = mix(u_body, u_rim, k * k * k) * cov;
    vec4 back = u_back_on != 0 ? texture(u_back, px * u_back_uv) * cov : vec4(0.0);
    f_color = body + (1.0 - body.a) * back;
    if (f_color.a <= 0.0) discard;
}
