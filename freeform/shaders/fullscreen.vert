#version 330 core
// fullscreen.vert: one triangle that covers the whole viewport (3 vertices, no attributes).
//
// Inputs:
//   gl_VertexID      builtin int    [index]  0, 1, 2
// Outputs:
//   gl_Position      builtin vec4   [clip]   (-1,-1), (3,-1), (-1,3): covers clip space once

void main() {
    vec2 corner = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
    gl_Position = vec4(corner, 0.0, 1.0);
}
