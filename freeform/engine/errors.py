"""Engine exceptions. Each names the stage and the element (vertex, face, parameter) at fault."""

from __future__ import annotations


class FreeformError(Exception):
    """Base class: every error the engine raises on bad input is one of these."""


class ComplexError(FreeformError):
    """The triangulation is not a valid complex (names the face or vertex)."""


class PackingError(FreeformError):
    """The circle packing could not be computed to the required accuracy."""


class ParameterError(FreeformError):
    """A parameter (tau, theta, layers, ...) is out of its valid range."""


class DesignFileError(FreeformError):
    """A design or complex file cannot be read (names the file and the field)."""


class LimitError(ParameterError):
    """A size is over one of the limits of :mod:`freeform.engine.limits` (checked before any
    memory is allocated for it)."""


class OutputError(FreeformError):
    """An output file cannot be written (names the target path and the operating system's
    reason)."""


#: echoed input is cut to about this many characters in a message
SHOW_CHARS = 80


def show(value: object, limit: int = SHOW_CHARS) -> str:
    """``repr(value)`` cut to about ``limit`` characters, for echoing input in a one-line message.

    >>> show("x" * 1000).endswith("…(1002 chars)")
    True
    >>> show(0.5)
    '0.5'
    """
    try:
        text = repr(value)
    except ValueError:  # an int over Python's digit limit for str()
        return f"<an integer of over {4300} digits>"
    text = text.replace("\n", "\\n")
    if len(text) <= limit:
        return text
    return f"{text[: limit - 20]}…({len(text)} chars)"


def cut(text: str, limit: int = SHOW_CHARS) -> str:
    """Plain text (a path, a name) cut to about ``limit`` characters for a message.

    >>> cut("a" * 200)[-13:]
    'a…(200 chars)'
    """
    text = str(text).replace("\n", "\\n")
    return text if len(text) <= limit else f"{text[: limit - 20]}…({len(text)} chars)"
