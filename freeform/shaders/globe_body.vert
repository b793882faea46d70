#version 330 core
// globe_body.vert: the geometry the globe's body is drawn on (no attributes), so that its
// fragments are the disk's and not the whole image's. Either the square around the silhouette
// (u_inner_px < 0: 4 vertices as a triangle strip), or, where opaque faces cover the whole
// front hemisphere and only the silhouette's edge can show the body, a ring from u_inner_px to
// just outside the rim (a triangle strip of 2 (RING + 1) vertices: a regular RING-gon whose
// outer vertices lie at (R + 1) / cos(π / RING), so that its edges stay outside the circle).
//
// Inputs:
//   gl_VertexID      builtin int    [index]  corner 0..3, or ring vertex 0..2 RING + 1
//   u_center_px      uniform vec2   [px]   GL pixel of the globe's centre
//   u_radius_px      uniform float  [px]   radius of the silhouette
//   u_inner_px       uniform float  [px]   inner radius of the ring; < 0: the square
//   u_px_per_world   uniform float  [px per world unit]  the view's scale (view.glsl)
//   u_px_offset      uniform vec2   [px]  GL pixel of the anchor (view.glsl)
//   u_tile_origin, u_tile_size  uniform vec2  [px]  the tile drawn, in the full image (view.glsl)
// Outputs:
//   gl_Position      builtin vec4   [clip]  a corner of the square of side 2 (R + 1) about the
//                                   centre, or of the ring
#include "view"

#define RING 256

uniform vec2 u_center_px;
uniform float u_radius_px;
uniform float u_inner_px;

void main() {
    vec2 p;
    if (u_inner_px < 0.0) {
        p = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1)) * 2.0 - 1.0;
        p *= u_radius_px + 1.0;
    } else {
        float a = 6.283185307179586 * float(gl_VertexID >> 1) / float(RING);
        float outer = (u_radius_px + 1.0) / cos(3.141592653589793 / float(RING));
        p = vec2(cos(a), sin(a)) * ((gl_VertexID & 1) == 0 ? outer : u_inner_px);
    }
    gl_Position = px_to_clip(u_center_px + p);
}
