"""How the viewer runs: its options (the command line's view options), the hooks tests and tools
put around every frame, and the error a frame raises when OpenGL reports one."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from freeform.render.errors import RenderError
from freeform.viewer.exhibition.schedule import Exhibition
from freeform.viewer.remote.control import Remote


class FrameError(RenderError):
    """OpenGL reported an error after a frame (the message names it)."""


@dataclass
class Options:
    """How the window runs (the command line's view options)."""

    size: tuple[int, int] = (1280, 720)
    fullscreen: bool = False
    monitor: int = 0
    vsync: bool = True
    frames: int | None = None  # quit after this many frames showing a design
    screenshot: str | None = None  # write the last frame here
    dt: float | None = None  # fixed clock step per frame (scripted runs); None: real time
    title: str = "freeform"
    exhibition: Exhibition | None = None
    remote: Remote | None = None  # remote control (--osc): its socket is bound already
    memory_log_s: float = 600.0  # log the memory in use this often (seconds of real time)
    start_timeout_s: float = 600.0  # scripted runs: give up if no design is shown by then
    rng_seed: int | None = None  # for the "new random seed" key (None: from the OS)
    finish_draw: bool = False  # wait for the GPU after drawing (honest draw times: bench)
    samples: int | None = None  # MSAA of the pattern (None: as the headless renderer does)
    max_fps: float = 60.0  # cap where vsync does not hold the loop back (not in scripted runs)


@dataclass
class Hooks:
    """Calls around every frame, for tests and tools (input injection, fault injection); each
    is called with the application (``app.App``)."""

    before_frame: Callable[..., None] | None = None
    #: between the backends' new frame and imgui's: where injected input events must go (the
    #: glfw backend queues the real cursor position in its new frame; later events win)
    inject_input: Callable[..., None] | None = None
    after_frame: Callable[..., None] | None = None
