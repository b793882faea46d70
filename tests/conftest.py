"""Shared test configuration: the helpers on the path, hypothesis kept quick, and the one place
the tests get a GL context, and the
compile note kept off stderr (``FREEFORM_QUIET``) (``freeform.render.gl.context.headless_context``).

Use the ``ctx`` fixture in every test that touches GL. It asserts ``ctx.error == 'GL_NO_ERROR'``
before the test (nothing left over) and after it (the test caused no GL error). Without EGL or a
usable OpenGL driver the GL tests are skipped with the reason, unless the environment variable
``FREEFORM_REQUIRE_GL=1`` is set (CI sets it): then they fail.

The tests mirror the package (``tests/engine/packing`` tests ``freeform/engine/packing``). Helper
modules that are not tests (``helpers``, ``reference``, ``render_imagecheck``, ``viewer_support``,
``case_process`` ...) live beside the tests that share them; their folders are put on
``sys.path`` here.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import moderngl
import pytest
from hypothesis import settings

TESTS = Path(__file__).parent
HELPERS = ("engine", "render", "shapes", "viewer", "cli")
for folder in (TESTS, *(TESTS / name for name in HELPERS)):
    sys.path.insert(0, str(folder))

# the one line freeform.engine.compiled prints when a kernel first compiles lands wherever a
# test process happens to cross its size or time threshold: the tests of stderr read without it
os.environ.setdefault("FREEFORM_QUIET", "1")

settings.register_profile("ci", max_examples=25, deadline=None)
settings.load_profile("ci")


@pytest.fixture(scope="session")
def gl_session() -> moderngl.Context:
    """The process's headless context, or skip/fail as the module docstring says."""
    # imported here, not at the top: the package is imported only once pytest has put the
    # repository on the path, so the doctests and the tests see the same modules
    from freeform.render.errors import RenderError
    from freeform.render.gl.context import headless_context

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
