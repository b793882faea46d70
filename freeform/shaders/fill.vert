#version 330 core
// fill.vert: filled faces as plain triangles (each face triangulated once on the CPU), one colour
// per vertex (every vertex belongs to one face, so a face is flat-coloured).
//
// Inputs:
//   a_pos            in vec2   [world, minus anchor]  triangle vertex
//   a_color          in vec4   [premultiplied rgba 0..1]  colour of the vertex's face
//   a_copy_px        in vec2   [px]  #define COPIES 1: per instance, a period copy's offset
//                    (view.glsl); one period's triangles are drawn once per copy
//   u_px_per_world   uniform float  [px per world unit]  the view's scale (view.glsl)
//   u_px_offset      uniform vec2   [px]  GL pixel of the anchor (view.glsl)
//   u_tile_origin, u_tile_size  uniform vec2  [px]  the tile drawn, in the full image (view.glsl)
// Outputs:
//   gl_Position      builtin vec4  [clip]
//   v_color          flat vec4 [premultiplied rgba 0..1]  face colour
#include "view"

in vec2 a_pos;
in vec4 a_color;

flat out vec4 v_color;

void main() {
    gl_Position = px_to_clip(world_to_px(a_pos));
    v_color = a_color;
}
