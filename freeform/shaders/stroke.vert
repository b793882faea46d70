#version 330 core
// stroke.vert: one quad per segment (instanced, 4 vertices as a triangle strip) for thick,
// anti-aliased lines and (#define BANDS 1) interlaced bands. The quad is the segment's
// rectangle grown by the half-width plus AA_PAD pixels on every side, and at a mitred end out to
// the mitre line; stroke.frag decides the exact coverage.
//
// Inputs:
//   gl_VertexID        builtin int  [index]  quad corner 0..3
//   a_p0, a_p1         in vec2   [world, minus anchor]  segment start and end
//   a_n0, a_n1         in vec2   [unit vector, world axes]  forward mitre normals at start / end
//   a_join             in vec2   [world]  per end: >= 0 a joint, mitred while half-width <= value,
//                                         round beyond; < 0 an open end (cap)
//   a_clip0, a_clip1   in vec4   [world minus anchor (xy), unit vector (zw)]  BANDS: centre point
//                                         and normal of a strip removed from the band (an
//                                         under-crossing: the over band plus its gap)
//   a_clip_hw          in vec2   [world]  BANDS: half-widths of the two removed strips (0: none)
//   a_fill             in float  [palette index]  BANDS: fill colour of the strand
//   u_half_width_px    uniform float  [px]     half the line width, in pixels
//   u_half_width_world  uniform float  [world]  the same half-width in world units (mitre test)
// Outputs:
//   gl_Position        builtin vec4   [clip]
//   v_a, v_b           flat vec2  [px]   segment ends in full-image GL pixels
//   v_d                flat vec2  [unit vector]  segment direction ((1, 0) if degenerate)
//   v_len              flat float [px]   segment length
//   v_n0, v_n1         flat vec2  [unit vector]  mitre normals
//   v_mode             flat ivec2 [enum]  END_CAP / END_ROUND / END_MITRE per end
//   v_hw               flat float [px]   half-width used for coverage (at least 0.5 px)
//   v_alpha            flat float [0..1] coverage scale for lines thinner than one pixel
//   v_clip0, v_clip1   flat vec4  [px (xy), unit vector (zw)]  BANDS: removed strips
//   v_clip_hw          flat vec2  [px]   BANDS: their half-widths (<= 0: none)
//   v_fill             flat float [palette index]  BANDS: fill colour index
#ifndef BANDS
#define BANDS 0
#endif
#include "view"
#include "stroke"

in vec2 a_p0;
in vec2 a_p1;
in vec2 a_n0;
in vec2 a_n1;
in vec2 a_join;
#if BANDS
in vec4 a_clip0;
in vec4 a_clip1;
in vec2 a_clip_hw;
in float a_fill;
#endif

uniform float u_half_width_px;
uniform float u_half_width_world;

flat out vec2 v_a;
flat out vec2 v_b;
flat out vec2 v_d;
flat out float v_len;
flat out vec2 v_n0;
flat out vec2 v_n1;
flat out ivec2 v_mode;
flat out float v_hw;
flat out float v_alpha;
#if BANDS
flat out vec4 v_clip0;
flat out vec4 v_clip1;
flat out vec2 v_clip_hw;
flat out float v_fill;
#endif

int end_mode(float join) {
    if (join < 0.0) {
        return END_CAP;
    }
    return (u_half_width_world <= join) ? END_MITRE : END_ROUND;
}

// How far the quad must reach past an end, along the segment, in pixels.
float end_reach(int mode, vec2 n, vec2 d, float r) {
    if (mode != END_MITRE) {
        return r;
    }
    // The mitre line crosses the edges of the padded strip (|offset| = r) at most r·tan(φ/2)
    // beyond the joint, where cos(φ/2) = n·d.
    float c = max(abs(dot(n, d)), 1e-3);
    return r * sqrt(max(1.0 - c * c, 0.0)) / c + AA_PAD;
}

void main() {
    vec2 a = world_to_px(a_p0);
    vec2 b = world_to_px(a_p1);
    vec2 ab = b - a;
    float len = length(ab);
    vec2 d = len > 1e-6 ? ab / len : vec2(1.0, 0.0);
    vec2 side = vec2(-d.y, d.x);
    float hw = max(u_half_width_px, 0.5);
    ivec2 mode = ivec2(end_mode(a_join.x), end_mode(a_join.y));
    float r = hw + AA_PAD;

    bool at_end = gl_VertexID >= 2;
    float along = at_end ? len + end_reach(mode.y, a_n1, d, r) : -end_reach(mode.x, a_n0, d, r);
    float across = (gl_VertexID & 1) == 1 ? r : -r;
    gl_Position = px_to_clip(a + d * along + side * across);

    v_a = a;
    v_b = b;
    v_d = d;
    v_len = len;
    v_n0 = a_n0;
    v_n1 = a_n1;
    v_mode = mode;
    v_hw = hw;
    v_alpha = min(2.0 * u_half_width_px, 1.0);
#if BANDS
    v_clip0 = vec4(world_to_px(a_clip0.xy), a_clip0.zw);
    v_clip1 = vec4(world_to_px(a_clip1.xy), a_clip1.zw);
    v_clip_hw = a_clip_hw * u_px_per_world;
    v_fill = a_fill;
#endif
}
