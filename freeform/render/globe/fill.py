"""The globe's faces on the GPU: flat triangles of unit vectors (globe_fill.vert), each face
triangulated in its tangent plane (``globe_faces.SphereFaceTriangles``) and, where the view's
scale needs it, its triangles split so that they follow the sphere (``dense``).

Per τ/θ frame ``update`` takes the point table: the fold check (and, rarely, a new
triangulation), then the positions of the face vertices and of the split's virtual ones, at the
level the last view asked for (the others are recomputed when a view asks for them). Per view
``draw`` sends the triangles with a vertex facing the eye (``cull.front_triangles``).
"""

from __future__ import annotations

import moderngl
import numpy as np

from freeform.render.gl.target import set_uniform
from freeform.render.globe.cull import front_triangles
from freeform.render.globe.dense import dense_faces, face_divisions, face_level, longest_edges
from freeform.render.globe.faces import SphereFaceTriangles
from freeform.render.globe.view import GlobeView
from freeform.render.scene.faces import FaceFill


def premultiplied_rows(colors: np.ndarray) -> np.ndarray:
    """(G, 4) float32 premultiplied from straight-alpha colours."""
    col = np.asarray(colors, np.float32).copy()
    col[:, :3] *= col[:, 3:]
    return col


def grown(buf: moderngl.Buffer, nbytes: int) -> moderngl.Buffer:
    """``buf``, reallocated (same GL name: vertex arrays keep it) if under ``nbytes``."""
    if buf.size < nbytes:
        buf.orphan(int(nbytes))
    return buf


class GlobeFill:
    """The visible faces ``faces`` (a ``FaceFill``; ``keep``: which of all the strands' faces
    they are, for a frame's colours) of a globe, on ``ctx`` with the shader library ``lib``."""

    def __init__(self, ctx, lib, faces: FaceFill, keep: np.ndarray, points3: np.ndarray):
        self.ctx, self.faces, self.keep = ctx, faces, keep
        self.vertex_face = np.repeat(np.arange(faces.count), np.diff(faces.ptr))
        self.face_rgba = premultiplied_rows(faces.colors)
        p = np.asarray(points3, np.float64)[faces.ids]
        self.triangles = SphereFaceTriangles(faces.ptr, p)
        self.prog = lib.program("globe_fill.vert", "globe_fill.frag", {})
        self.pos = ctx.buffer(reserve=12 * len(p))
        self.col = ctx.buffer(reserve=16 * len(p))
        self.ibo = ctx.buffer(reserve=max(12 * len(self.triangles.tri), 12))
        self.vao = ctx.vertex_array(
            self.prog,
            [(self.pos, "3f", "a_pos3"), (self.col, "4f", "a_color")],
            index_buffer=self.ibo,
            index_element_size=4,
        )
        self._splits: dict = {}  # level → (tri, Virtual, virtual vertices' faces)
        self._divisions: dict = {}  # level → (G,) n of each face's split
        self._frame = self._colors = 0  # counts of frames and of colour changes
        self._pos_key = self._col_key = None  # (level, count) of what the buffers hold
        self.p32 = np.zeros((0, 3), np.float32)
        self.p = p
        self._longest = float(longest_edges(self.triangles.tri, p).max(initial=0.0))

    def set_colors(self, colors: np.ndarray) -> None:
        """Colours ``(G_all, 4)`` straight alpha for every face of the strands (the deviation
        style's, per frame)."""
        self.face_rgba = premultiplied_rows(np.asarray(colors)[self.keep])
        self._colors += 1

    def update(self, points3: np.ndarray) -> None:
        """Take a τ/θ frame's point table (``(P, 3)`` unit vectors)."""
        self.p = np.asarray(points3, np.float64)[self.faces.ids]
        if self.triangles.update(self.p):
            # a face was triangulated anew: its split too (the longest edge, which picks the
            # level, and each face's divisions are kept: the faces' corners stay the same, and
            # so do the virtual vertices' faces, hence their colours)
            self._splits = {}
        self._frame += 1

    def _split(self, lv):
        if lv not in self._splits:
            t = self.triangles
            if lv is None:
                self._splits[lv] = (t.tri, None, np.zeros(0, np.int64))
            else:
                if lv not in self._divisions:
                    self._divisions[lv] = face_divisions(t.tri, t.face_of_tri, self.p, lv)
                n = self._divisions[lv]
                self._splits[lv] = dense_faces(t.tri, t.face_of_tri, len(self.p), n)
        return self._splits[lv]

    def draw(self, view: GlobeView, view_uniforms, shade: float) -> None:
        """The front triangles of ``view`` (the program's view uniforms set by
        ``view_uniforms(prog, view)``), lit by ``shade`` toward the horizon."""
        lv = face_level(self._longest, float(view.radius_px))
        tri, virtual, vface = self._split(lv)
        if self._pos_key != (lv, self._frame):
            p = self.p if virtual is None else virtual.points(self.p)
            self.p32 = p.astype(np.float32)
            grown(self.pos, self.p32.nbytes).write(self.p32.tobytes())
            self._pos_key = (lv, self._frame)
        if self._col_key != (lv, self._colors):
            rgba = self.face_rgba[np.concatenate([self.vertex_face, vface])]
            grown(self.col, rgba.nbytes).write(rgba.tobytes())
            self._col_key = (lv, self._colors)
        front = front_triangles(tri, view.facing(self.p32))
        if not len(front):
            return
        grown(self.ibo, 12 * len(front)).write(front.astype(np.uint32).tobytes())
        view_uniforms(self.prog, view)
        set_uniform(self.prog, "u_side", 1)
        set_uniform(self.prog, "u_shade", shade)
        self.vao.render(moderngl.TRIANGLES, vertices=3 * len(front))

    def release(self) -> None:
        for obj in (self.vao, self.ibo, self.col, self.pos):
            obj.release()


__all__ = ["GlobeFill", "grown", "premultiplied_rows"]
