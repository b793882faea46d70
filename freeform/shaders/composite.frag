#version 330 core
// composite.frag: colours a translucent line layer's coverage buffer (drawn by pattern.frag
// with COVERAGE 1) onto the target, premultiplied "over" blending (ONE, ONE_MINUS_SRC_ALPHA).
// Runs on a full-viewport triangle. colour = u_color · coverage.
//
// Inputs:
//   u_coverage      uniform sampler2D  [coverage 0..1]  the layer, same size as the viewport
//   u_color         uniform vec4       [premultiplied rgba 0..1]  line colour
// Outputs:
//   f_color         out vec4           [premultiplied rgba 0..1]

uniform sampler2D u_coverage;
uniform vec4 u_color;

out vec4 f_color;

void main() {
    vec4 c = texelFetch(u_coverage, ivec2(gl_FragCoord.xy), 0);
    f_color = u_color * c.r;
    if (f_color.a <= 0.0) discard;
}
