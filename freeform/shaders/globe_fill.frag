#version 330 core
// globe_fill.frag: writes the face colour on the hemisphere of this pass (fill.frag's globe
// variant; edges smoothed by multisampling as in the plane).
//
// Inputs:
//   v_color          flat vec4  [premultiplied rgba 0..1]  face colour
//   v_facing         in float   [ratio]  interpolated facing (globe.glsl)
//   u_side, u_center_px, u_radius_px, u_shade, u_facing_max  uniform  [enum, px, ratio]  see
//                    globe_side.glsl
//   u_px_per_world   uniform float  [px per world unit]  the view's scale (view.glsl)
//   u_px_offset      uniform vec2   [px]  GL pixel of the anchor (view.glsl)
//   u_tile_origin, u_tile_size  uniform vec2  [px]  the tile drawn, in the full image (view.glsl)
// Outputs:
//   f_color          out vec4   [premultiplied rgba 0..1]  blended "over" (ONE, ONE_MINUS_SRC_ALPHA)
#define FRAGMENT 1
#include "view"
#include "globe_side"

flat in vec4 v_color;
in float v_facing;

out vec4 f_color;

void main() {
    if (globe_hidden(v_facing)) discard;
    f_color = globe_lit(v_color, v_facing) * globe_rim();
}
