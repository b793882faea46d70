// view.glsl: the world → pixel → clip transform shared by every pass (include "view").
//
// World points reach the GPU as float32 offsets from an anchor point chosen on the CPU (float64),
// so precision does not depend on how far the design sits from the world origin. Pixels are
// "GL pixels" of the FULL image: X right from its left edge, Y up from its bottom edge. A tile
// only changes u_tile_origin / u_tile_size, never the pixel coordinates of the geometry, which is
// what makes a tiled render equal to the untiled one.
//
// Inputs:
//   u_px_per_world   uniform float  [px per world unit]  scale of the view
//   u_px_offset      uniform vec2   [px]    GL-pixel position of the anchor (world point 0 in buffers)
//   u_tile_origin    uniform vec2   [px]    bottom-left corner of the tile being drawn, integers
//   u_tile_size      uniform vec2   [px]    width and height of the tile (= the viewport)
//   a_copy_px        in vec2   [px]  (vertex stages, #define COPIES 1) per instance: the lattice
//                    translation of the period copy being drawn, times u_px_per_world (computed
//                    in float64 on the CPU, so a far copy loses no precision); world_to_px adds
//                    it, so one period's buffers draw every copy of a wallpaper
//                    (render/wallpaper/stamped.py). Without COPIES it is absent and 0.
// Outputs (functions):
//   world_to_px(p)   vec2  [px]     anchor-relative world point → full-image GL pixel
//   px_to_clip(q)    vec4  [clip]   full-image GL pixel → clip coordinates of the tile
//   frag_px()        vec2  [px]     (fragment shaders, #define FRAGMENT) pixel centre of the fragment

uniform float u_px_per_world;
uniform vec2 u_px_offset;
uniform vec2 u_tile_origin;
uniform vec2 u_tile_size;

#ifndef COPIES
#define COPIES 0
#endif
#if COPIES && !defined(FRAGMENT)
in vec2 a_copy_px;
vec2 world_to_px(vec2 p) {
    return p * u_px_per_world + (u_px_offset + a_copy_px);
}
#else
vec2 world_to_px(vec2 p) {
    return p * u_px_per_world + u_px_offset;
}
#endif

vec4 px_to_clip(vec2 q) {
    return vec4((q - u_tile_origin) * (2.0 / u_tile_size) - 1.0, 0.0, 1.0);
}

#ifdef FRAGMENT
vec2 frag_px() {
    // gl_FragCoord.xy is the pixel centre (i + 0.5) in the tile; the origin is an integer, so the
    // sum is exact in float32 for images up to 2^23 pixels.
    return gl_FragCoord.xy + u_tile_origin;
}
#endif
