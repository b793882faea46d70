// globe_stroke.glsl: pattern.vert's inputs on the globe (include "globe_stroke" after "globe",
// in pattern.vert with #define GLOBE 1).
//
// pattern.vert expands each run in screen space from its four (bands: six) points in pixels,
// which it gets as world_to_px(a_ab.xy) and so on. On the globe those points are unit vectors:
// the macros below make a_ab, a_nbr and a_clip0 the *projected* points and world_to_px the
// identity, so pattern.vert's whole screen-space expansion (mitres, caps, cuts) runs unchanged
// on the projection. A run (one great-circle arc: strands are geodesic through midpoints and
// crossings) is drawn as its chord, whose sag 1 − cos(α/2) for an arc of α radians stays under
// a pixel for 300 rosettes on a 720-pixel globe (measured: render/globe/draw.py).
//
// Inputs:
//   a_a3, a_b3          in vec3   [unit vector]  run start and end
//   a_prev3, a_next3    in vec3   [unit vector]  far ends of the neighbouring runs
//   a_o03, a_o13        in vec3   [unit vector]  BANDS: the cut's two points on the over strand
//   (and globe.glsl's uniforms)
// Outputs:
//   globe_width_k()     vec2 [ratio]  the foreshortening of widths (globe.glsl's globe_k) at a (x)
//                                and b (y): pattern.vert multiplies every width by it (the
//                                plane's local widths, v_k)
//   v_facing            flat vec2 [ratio]  globe_facing at a (x) and b (y): pattern.frag keeps the
//                                pixels on the hemisphere it draws (globe_side.glsl)

in vec3 a_a3;
in vec3 a_b3;
in vec3 a_prev3;
in vec3 a_next3;
#if BANDS
in vec3 a_o03;
in vec3 a_o13;
#define a_clip0 vec4(globe_px(a_o03), globe_px(a_o13))
#endif
#define a_ab vec4(globe_px(a_a3), globe_px(a_b3))
#define a_nbr vec4(globe_px(a_prev3), globe_px(a_next3))
#define world_to_px(p) (p)

flat out vec2 v_facing;

vec2 globe_width_k() {
    return vec2(globe_k(a_a3), globe_k(a_b3));
}

// After pattern.vert has placed the corner: the facing at the run's ends for pattern.frag. The
// runs a pass is sent are only those with pixels on its hemisphere (render/globe/cull.py).
void globe_facing_out() {
    v_facing = vec2(globe_facing(a_a3), globe_facing(a_b3));
}
