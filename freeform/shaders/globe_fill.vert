#version 330 core
// globe_fill.vert: the faces on the globe as plain triangles (fill.vert's globe variant): each
// face triangulated once in its tangent plane on the CPU (render/globe_draw.py), its vertices
// unit vectors projected here, so a turning globe uploads nothing. Triangles are flat chords of
// the sphere; their edges are the strands' chords (globe_stroke.glsl), so faces and strokes
// meet.
//
// Inputs:
//   a_pos3           in vec3   [unit vector]  triangle vertex
//   a_center3        in vec3   [unit vector]  the centroid of the vertex's face
//   a_reach          in float  [sphere radii]  the face's largest chord from its centroid to
//                              a vertex: a face whose centroid's facing is below −reach lies
//                              wholly behind, and every vertex of it (deciding alike) is moved
//                              to one point off screen in the front pass, so it costs no
//                              fragments (facing changes by at most the chord: globe.glsl)
//   u_side           uniform int  [enum]  the pass (globe_side.glsl): 1 front, 0 back
//   a_color          in vec4   [premultiplied rgba 0..1]  colour of the vertex's face
//   (globe.glsl's and view.glsl's tile uniforms)
// Outputs:
//   gl_Position      builtin vec4  [clip]
//   v_color          flat vec4 [premultiplied rgba 0..1]  face colour
//   v_facing         out float [ratio]  globe_facing, interpolated (globe_fill.frag)
#include "view"
#include "globe"

in vec3 a_pos3;
in vec3 a_center3;
in float a_reach;
in vec4 a_color;
uniform int u_side;

flat out vec4 v_color;
out float v_facing;

void main() {
    gl_Position = px_to_clip(globe_px(a_pos3));
    v_color = a_color;
    v_facing = globe_facing(a_pos3);
    float fc = globe_facing(a_center3);
    if (u_side == 1 ? fc < -a_reach : fc >= a_reach) {
        gl_Position = vec4(-2.0, -2.0, 0.0, 1.0);
    }
}
