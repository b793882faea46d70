#version 330 core
// background.frag: the background, a flat colour or a vertical gradient (#define GRADIENT 1).
//
// The gradient runs over the FULL image (not the tile), from u_color_bottom at Y = 0 to u_color at
// Y = u_image_height, so tiles join without a seam.
//
// Inputs:
//   u_color          uniform vec4   [premultiplied rgba 0..1]  colour (top colour with GRADIENT)
//   u_color_bottom   uniform vec4   [premultiplied rgba 0..1]  bottom colour (GRADIENT only)
//   u_image_height   uniform float  [px]   height of the full image (GRADIENT only)
//   u_px_per_world   uniform float  [px per world unit]  the view's scale (view.glsl)
//   u_px_offset      uniform vec2   [px]  GL pixel of the anchor (view.glsl)
//   u_tile_origin, u_tile_size  uniform vec2  [px]  the tile drawn, in the full image (view.glsl)
// Outputs:
//   f_color          out vec4       [premultiplied rgba 0..1]  written without blending
#ifndef GRADIENT
#define GRADIENT 0
#endif
#define FRAGMENT 1
#include "view"

uniform vec4 u_color;
#if GRADIENT
uniform vec4 u_color_bottom;
uniform float u_image_height;
#endif

out vec4 f_color;

void main() {
#if GRADIENT
    float t = clamp(frag_px().y / u_image_height, 0.0, 1.0);
    f_color = mix(u_color_bottom, u_color, t);
#else
    f_color = u_color;
#endif
}
