#version 330 core
// composite.frag: colours one layer's coverage buffer (drawn by stroke.frag) onto the target,
// premultiplied "over" blending (ONE, ONE_MINUS_SRC_ALPHA). Runs on a full-viewport triangle.
//
// BANDS 0: colour = u_color · coverage.
// BANDS 1: colour = fill · core + u_outline · (band − core), fill = u_fills[index] from the
//          index channel (so every strand can have its own fill colour).
//
// Inputs:
//   u_coverage      uniform sampler2D  [coverage 0..1]  the layer, same size as the viewport
//   u_color         uniform vec4       [premultiplied rgba 0..1]  line colour (BANDS 0)
//   u_outline       uniform vec4       [premultiplied rgba 0..1]  band outline colour (BANDS 1)
//   u_fills         uniform vec4[MAX_FILLS]  [premultiplied rgba 0..1]  fill palette (BANDS 1)
//   u_fill_count    uniform int        [count]  number of valid u_fills entries (BANDS 1)
// Outputs:
//   f_color         out vec4           [premultiplied rgba 0..1]
#ifndef BANDS
#define BANDS 0
#endif
#ifndef MAX_FILLS
#define MAX_FILLS 64
#endif

uniform sampler2D u_coverage;
#if BANDS
uniform vec4 u_outline;
uniform vec4 u_fills[MAX_FILLS];
uniform int u_fill_count;
#else
uniform vec4 u_color;
#endif

out vec4 f_color;

void main() {
    vec4 c = texelFetch(u_coverage, ivec2(gl_FragCoord.xy), 0);
#if BANDS
    int index = int(c.b + 0.5) - 1;
    vec4 fill = (index >= 0) ? u_fills[clamp(index, 0, max(u_fill_count - 1, 0))] : vec4(0.0);
    f_color = fill * c.g + u_outline * max(c.r - c.g, 0.0);
#else
    f_color = u_color * c.r;
#endif
    if (f_color.a <= 0.0) discard;
}
