#version 330 core
// globe_line.frag: a back-hemisphere line's pixel (globe_line.vert): the colour where the
// interpolated facing is behind the horizon, nothing in front of it (a run across the horizon
// is cut there; the front pass draws the rest).
//
// Inputs:
//   v_facing         in float   [ratio]  interpolated facing (globe.glsl)
//   v_ink            in float   [ratio]  the foreshortening (globe_line.vert)
//   u_color          uniform vec4  [premultiplied rgba 0..1]  the line colour, its alpha the
//                    line's ink per pixel of length
// Outputs:
//   f_color          out vec4   [premultiplied rgba 0..1]  blended "over"
in float v_facing;
in float v_ink;
uniform vec4 u_color;

out vec4 f_color;

void main() {
    if (v_facing >= 0.0) discard;
    f_color = u_color * min(v_ink, 1.0);
}
