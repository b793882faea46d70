#version 330 core
// globe_fill.vert: the faces on the globe as plain triangles (fill.vert's globe variant): each
// face triangulated once in its tangent plane on the CPU (render/globe/draw.py), its vertices
// unit vectors projected here, so a turning globe uploads no coordinates (only the indices of
// the triangles that face the eye: render/globe/cull.py). Triangles are flat chords of the
// sphere; their edges are the strands' chords (globe_stroke.glsl), so faces and strokes meet.
//
// Inputs:
//   a_pos3           in vec3   [unit vector]  triangle vertex
//   a_color          in vec4   [premultiplied rgba 0..1]  colour of the vertex's face
//   u_px_per_world   uniform float  [px per world unit]  the view's scale (view.glsl)
//   u_px_offset      uniform vec2   [px]  GL pixel of the anchor (view.glsl)
//   u_tile_origin, u_tile_size  uniform vec2  [px]  the tile drawn, in the full image (view.glsl)
//   u_rot, u_eye, u_focal_px, u_center_px, u_radius_px  uniform  [rotation, sphere radii, px]
//                    the globe's projection (globe.glsl)
// Outputs:
//   gl_Position      builtin vec4  [clip]
//   v_color          flat vec4 [premultiplied rgba 0..1]  face colour
//   v_facing         out float [ratio]  globe_facing, interpolated (globe_fill.frag)
#include "view"
#include "globe"

in vec3 a_pos3;
in vec4 a_color;

flat out vec4 v_color;
out float v_facing;

void main() {
    gl_Position = px_to_clip(globe_px(a_pos3));
    v_color = a_color;
    v_facing = globe_facing(a_pos3);
}
