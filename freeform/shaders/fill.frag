#version 330 core
// fill.frag: writes the face colour; edges are smoothed by multisampling (the target is MSAA),
// and faces sharing an edge split its samples exactly, so no background shows between them.
//
// Inputs:
//   v_color          flat vec4  [premultiplied rgba 0..1]  face colour
// Outputs:
//   f_color          out vec4   [premultiplied rgba 0..1]  blended "over" (ONE, ONE_MINUS_SRC_ALPHA)

flat in vec4 v_color;

out vec4 f_color;

void main() {
    f_color = v_color;
}
