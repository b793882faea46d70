"""Names a package gives from a module it imports on first use (PEP 562), so that importing the
package stays cheap (``freeform``: the command line's ``--help``; ``freeform.render``: no GL).
No numpy here."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from types import ModuleType
from typing import Any


def first_use(
    package: str, namespace: dict[str, Any], names: Sequence[str], load: Callable[[], ModuleType]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of the package ``package`` (its ``globals()`` is
    ``namespace``): each of ``names`` is taken from the module ``load()`` imports, the first time
    it is asked for, and kept in the namespace; ``dir()`` lists them before then, for tab
    completion."""

    def __getattr__(name: str) -> Any:
        if name not in names:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(load(), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(names))

    return __getattr__, __dir__
