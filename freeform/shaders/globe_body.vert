#version 330 core
// globe_body.vert: the square around the globe's silhouette (4 vertices as a triangle strip, no
// attributes), so that the body's fragments are the disk's and not the whole image's.
//
// Inputs:
//   gl_VertexID      builtin int    [index]  corner 0..3
//   u_center_px      uniform vec2   [px]   GL pixel of the globe's centre
//   u_radius_px      uniform float  [px]   radius of the silhouette
//   (view.glsl's tile uniforms)
// Outputs:
//   gl_Position      builtin vec4   [clip]  a corner of the square of side 2 (R + 1) about it
#include "view"

uniform vec2 u_center_px;
uniform float u_radius_px;

void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1)) * 2.0 - 1.0;
    gl_Position = px_to_clip(u_center_px + corner * (u_radius_px + 1.0));
}
