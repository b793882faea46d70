"""The one place the render tests get a GL context: ``freeform.render.gl.context.headless_context``.

Use the ``ctx`` fixture in every test that touches GL. It asserts ``ctx.error == 'GL_NO_ERROR'``
before the test (nothing left over) and after it (the test caused no GL error).

Without EGL / a usable OpenGL driver the GL tests are skipped with the reason, unless the
environment variable ``FREEFORM_REQUIRE_GL=1`` is set (CI sets it): then they fail.
"""

from __future__ import annotations

import os

import moderngl
import pytest

from freeform.render.errors import RenderError
from freeform.render.gl.context import headless_context


@pytest.fixture(scope="session")
def gl_session() -> moderngl.Context:
    """The process's headless context, or skip/fail as the module docstring says."""
    try:
        return headless_context()
    except RenderError as exc:
        if os.environ.get("FREEFORM_REQUIRE_GL") == "1":
            pytest.fail(f"FREEFORM_REQUIRE_GL=1 but no OpenGL: {exc}", pytrace=False)
        pytest.skip(f"no headless OpenGL (set FREEFORM_REQUIRE_GL=1 to fail instead): {exc}")


@pytest.fixture
def ctx(gl_session: moderngl.Context) -> moderngl.Context:
    """The GL context, checked for errors before and after the test."""
    before = gl_session.error
    assert before == "GL_NO_ERROR", f"a GL error was pending before the test: {before}"
    yield gl_session
    after = gl_session.error
    assert after == "GL_NO_ERROR", f"the test left a GL error: {after}"


@pytest.fixture(scope="module")
def sheared():
    """A random torus design whose lattice is sheared (w2 not perpendicular to w1): the
    wallpaper tests' case where copies are not on a rectangular grid."""
    from freeform.engine.complex.torus import torus_random
    from freeform.engine.design.planar import build_design

    d = build_design(torus_random(60, 2))
    lat = d.structure.packing.lattice
    assert abs(lat[1][0]) > 1e-3 * abs(lat[1][1])
    return d
