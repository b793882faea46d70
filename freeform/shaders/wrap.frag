#version 330 core
// wrap.frag: a wallpaper whose periods are a few pixels across, drawn from one period's image
// (render/wallpaper/period_texture.py) instead of its geometry: every pixel is the mean of k × k samples
// of the period texture, each sample's world point wrapped into the base period cell by the
// lattice. Runs on a full-viewport triangle (fullscreen.vert), written without blending.
//
// The period texture holds the wallpaper (background included, premultiplied) over the base
// cell {u·w1 + v·w2 : u, v in [0, 1)} placed at the anchor, plus a margin, drawn k times finer
// than the image; a sample is read bilinearly at its exact place (nearest texels would shift
// samples by up to half a texel, which beats against the lattice in visible stripes), and the
// k × k box filter replaces the strokes' analytic coverage (differences stay on anti-aliased
// edges: render/wallpaper/period_texture.py's tolerance).
//
// Inputs:
//   u_period         uniform sampler2D  [premultiplied rgba 0..1]  the period texture
//   u_tex_offset     uniform vec2   [texels]  texel position of the anchor (world − anchor = 0)
//   u_tex_scale      uniform float  [texels per world unit]  k · u_px_per_world
//   u_lattice        uniform mat2   [world]   columns w1, w2: the lattice vectors
//   u_to_lattice     uniform mat2   [1/world] its inverse: world − anchor → lattice coordinates
//   u_samples        uniform int    [count]   k, samples per pixel along each axis (>= 1)
//   u_px_per_world   uniform float  [px per world unit]  the view's scale (view.glsl)
//   u_px_offset      uniform vec2   [px]  GL pixel of the anchor (view.glsl)
//   u_tile_origin, u_tile_size  uniform vec2  [px]  the tile drawn, in the full image (view.glsl)
// Outputs:
//   f_color          out vec4       [premultiplied rgba 0..1]
#define FRAGMENT 1
#include "view"

uniform sampler2D u_period;
uniform vec2 u_tex_offset;
uniform float u_tex_scale;
uniform mat2 u_lattice;
uniform mat2 u_to_lattice;
uniform int u_samples;

out vec4 f_color;

void main() {
    vec2 centre = frag_px();
    ivec2 last = textureSize(u_period, 0) - 1;
    vec2 size = vec2(last + 1);
    float k = float(u_samples);
    vec4 sum = vec4(0.0);
    for (int j = 0; j < u_samples; ++j) {
        for (int i = 0; i < u_samples; ++i) {
            vec2 q = centre + (vec2(float(i), float(j)) + 0.5) / k - 0.5;
            vec2 w = (q - u_px_offset) / u_px_per_world;  // world − anchor
            vec2 c = fract(u_to_lattice * w);               // lattice coordinates in [0, 1)
            vec2 t = (u_lattice * c) * u_tex_scale + u_tex_offset;
            sum += texture(u_period, clamp(t, vec2(0.5), vec2(last) + 0.5) / size);
        }
    }
    f_color = sum / (k * k);
}
