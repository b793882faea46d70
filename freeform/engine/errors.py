"""Engine exceptions. Each names the stage and the element (vertex, face, parameter) at fault."""

from __future__ import annotations


class FreeformError(Exception):
    """Base class: every error the engine raises on bad input is one of these."""


class ComplexError(FreeformError):
    """The triangulation is not a valid complex (names the face or vertex)."""


class PackingError(FreeformError):
    """The circle packing could not be computed to the required accuracy."""


class ParameterError(FreeformError):
    """A parameter (tau, theta, layers, ...) is out of its valid range.

    Raised by a record's validation (:meth:`about`), it knows the parameter (``param``, the
    field's name) and what is wrong with it (``problem``, the text after the name), so that each
    edge names the parameter its own way: the library by its name (``tau must be …``), the
    command line by its flag (``--tau must be …``, :meth:`named`), a design file by its field.
    ``others``: the names of other parameters the problem mentions, named the same way.
    """

    def __init__(
        self,
        message: str = "",
        param: str | None = None,
        problem: str | None = None,
        others: tuple[str, ...] = (),
    ) -> None:
        super().__init__(message)
        self.param, self.problem, self.others = param, problem, others

    @classmethod
    def about(cls, param: str, problem: str, others: tuple[str, ...] = ()) -> ParameterError:
        """The error of parameter ``param``: ``param + problem`` (``problem``: ``" must be …"``
        or ``": … is not one of …"``)."""
        return cls(param + problem, param, problem, others)

    def named(self, name) -> ParameterError:
        """The same error with every parameter named as ``name(param)`` says (a callable, or a
        mapping from names to names; a name it does not give stays); an error that names no
        parameter, or one already named, is returned as it is.

        >>> e = ParameterError.about("tau", " must be below 1")
        >>> str(e.named({"tau": "--tau"}))
        '--tau must be below 1'
        """
        if self.problem is None or self.param is None:
            return self
        rename = name if callable(name) else (lambda n: name.get(n, n))
        problem = self.problem
        for other in self.others:
            problem = problem.replace(other, rename(other))
        return type(self)(rename(self.param) + problem)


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


def not_one_of(value: object, choices) -> str:
    """The text after a field's name for a value that is none of its choices, with the nearest
    choice where one is close (a misspelling).

    >>> not_one_of("newtn", ("newton", "cs"))
    ": 'newtn' is not one of newton, cs; did you mean newton?"
    """
    import difflib

    names = [str(c) for c in choices]
    near = difflib.get_close_matches(value, names, n=1) if isinstance(value, str) else []
    hint = f"; did you mean {near[0]}?" if near else ""
    return f": {show(value)} is not one of {', '.join(names)}{hint}"
