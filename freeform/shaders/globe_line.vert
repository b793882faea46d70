#version 330 core
// globe_line.vert: the back hemisphere's runs as GL lines (two vertices a run), drawn at half
// resolution into the back texture (render/globe/draw.py). Seen only through the translucent
// body, a faint hint of the far side, it needs neither the strokes' mitred joints nor their
// coverage: a one-pixel line there is two pixels once the texture is sampled back up, its ink
// set by u_color's alpha (the line's width in those pixels) times the foreshortening there
// (globe.glsl's globe_k, as the strokes' widths), and GL's diamond-exit rule draws a joint's
// pixel once, so that consecutive runs of a strand do not darken where they meet.
//
// Inputs:
//   a_pos3           in vec3   [unit vector]  run end
//   u_px_per_world   uniform float  [px per world unit]  the view's scale (view.glsl)
//   u_px_offset      uniform vec2   [px]  GL pixel of the anchor (view.glsl)
//   u_tile_origin, u_tile_size  uniform vec2  [px]  the tile drawn, in the full image (view.glsl)
//   u_rot, u_eye, u_focal_px, u_center_px, u_radius_px  uniform  [rotation, sphere radii, px]
//                    the globe's projection (globe.glsl)
// Outputs:
//   gl_Position      builtin vec4  [clip]
//   v_facing         out float [ratio]  globe_facing, interpolated (globe_line.frag)
//   v_ink            out float [ratio]  globe_k, the share of u_color's alpha drawn here
#include "view"
#include "globe"

in vec3 a_pos3;

out float v_facing;
out float v_ink;

void main() {
    gl_Position = px_to_clip(globe_px(a_pos3));
    v_facing = globe_facing(a_pos3);
    v_ink = globe_k(a_pos3);
}
