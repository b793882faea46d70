"""The one cached loader of the GLSL files in ``freeform/shaders``.

Conventions (docs/architecture.md, *Shaders*):

- ``#version`` is line 1 of every stage file. Variants are made by injecting ``#define``s after
  line 1, followed by ``#line 2 0``, so compiler messages keep the file's own line numbers.
- Snippets (``*.glsl``) are registered as moderngl includes, ``ctx.includes['view']``, and pulled
  in with ``#include "view"``. Each include is given its own GLSL *source-string number* (a
  ``#line 1 N`` at its top, and ``#line n+1 0`` after the ``#include`` line), so an error inside a
  snippet reports the snippet's file and line.
- Compile and link errors are re-raised as ``ShaderError`` naming the file(s), with the
  compiler's ``string:line(col)`` locations rewritten as ``file:line:col``.

Files are read through ``importlib.resources`` so this works from an installed wheel.
"""

from __future__ import annotations

import functools
import importlib.resources
import re
import weakref
from collections.abc import Mapping
from importlib.resources.abc import Traversable
from pathlib import Path

import moderngl

from freeform.render.errors import ShaderError

STAGE_SUFFIXES = (".vert", ".frag", ".geom")
SNIPPET_SUFFIX = ".glsl"
_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_LOCATION = re.compile(r"^(\d+):(\d+)\((\d+)\):\s*(.*)$")
_STAGE_HEADINGS = {
    "vertex_shader": "vertex",
    "fragment_shader": "fragment",
    "geometry_shader": "geometry",
}

Defines = Mapping[str, str | int | float | bool]


class ShaderLibrary:
    """Shader files under one folder (a package resource or a plain directory), read once.

    Programs are cached per context and per (files, defines); the cache dies with the context.
    """

    def __init__(self, root: Traversable | Path) -> None:
        self.root = root
        self._programs: weakref.WeakKeyDictionary[moderngl.Context, dict] = (
            weakref.WeakKeyDictionary()
        )

    @functools.cached_property
    def names(self) -> tuple[str, ...]:
        """Every shader file name (stages and snippets), sorted."""
        suffixes = (*STAGE_SUFFIXES, SNIPPET_SUFFIX)
        return tuple(
            sorted(p.name for p in self.root.iterdir() if p.is_file() and p.name.endswith(suffixes))
        )

    @functools.cached_property
    def snippets(self) -> tuple[str, ...]:
        """Include names (file stems of ``*.glsl``), sorted; index + 1 is the source-string id."""
        return tuple(n[: -len(SNIPPET_SUFFIX)] for n in self.names if n.endswith(SNIPPET_SUFFIX))

    @functools.cache  # noqa: B019 - one library per folder, lives as long as the process
    def source(self, name: str) -> str:
        """The text of shader file ``name`` (cached). Raises ``ShaderError`` if it is missing."""
        if name not in self.names:
            raise ShaderError(f"no shader file {name!r} in {self.root}; have {list(self.names)}")
        return self.root.joinpath(name).read_text(encoding="utf-8")

    def _file_for_string(self, string_id: int, stage_file: str) -> str:
        if string_id == 0:
            return stage_file
        if 1 <= string_id <= len(self.snippets):
            return self.snippets[string_id - 1] + SNIPPET_SUFFIX
        return f"{stage_file} (source string {string_id})"

    def register_includes(self, ctx: moderngl.Context) -> None:
        """Register every snippet as ``ctx.includes[stem]``, tagged with its source-string id."""
        for i, stem in enumerate(self.snippets, start=1):
            text = self.source(stem + SNIPPET_SUFFIX)
            ctx.includes[stem] = f"#line 1 {i}\n{text}" + ("" if text.endswith("\n") else "\n")

    def assemble(self, name: str, defines: Defines | None = None) -> str:
        """Stage file ``name`` with ``#define``s injected after ``#version`` and ``#line`` fixes.

        >>> lib = ShaderLibrary(importlib.resources.files("freeform.shaders"))
        >>> lib.assemble("background.frag", {"GRADIENT": True}).splitlines()[:3]
        ['#version 330 core', '#define GRADIENT 1', '#line 2 0']
        """
        lines = self.source(name).split("\n")
        if not lines[0].startswith("#version"):
            raise ShaderError(f"{name}:1: line 1 must be the #version directive")
        out = [lines[0]]
        for key, value in sorted((defines or {}).items()):
            if not _IDENT.match(key):
                raise ShaderError(f"{name}: invalid #define name {key!r}")
            if isinstance(value, bool):
                value = int(value)
            out.append(f"#define {key} {value}")
        out.append("#line 2 0")
        for lineno, line in enumerate(lines[1:], start=2):
            out.append(line)
            match = _INCLUDE.match(line)
            if match:
                if match.group(1) not in self.snippets:
                    raise ShaderError(
                        f"{name}:{lineno}: unknown include {match.group(1)!r}; "
                        f"have {list(self.snippets)}"
                    )
                out.append(f"#line {lineno + 1} 0")
        return "\n".join(out)

    def _explain(self, exc: Exception, files: Mapping[str, str]) -> str:
        """Rewrite a moderngl compile/link log so every location names its file."""
        text = str(exc)
        stage = None
        out: list[str] = []
        for raw in text.splitlines():
            line = raw.strip()
            if line in _STAGE_HEADINGS:
                stage = _STAGE_HEADINGS[line]
                out.append(f"in {files.get(stage, '?')} ({stage} shader):")
                continue
            if not line or set(line) == {"="}:
                continue
            match = _LOCATION.match(line)
            if match and stage is not None:
                string_id, lineno, col, msg = match.groups()
                where = self._file_for_string(int(string_id), files.get(stage, "?"))
                out.append(f"  {where}:{lineno}:{col}: {msg}")
            else:
                out.append(f"  {line}")
        return "\n".join(out)

    def program(
        self,
        ctx: moderngl.Context,
        vertex: str,
        fragment: str,
        defines: Defines | None = None,
        geometry: str | None = None,
    ) -> moderngl.Program:
        """The linked program from these stage files and defines (compiled once per context)."""
        key = (vertex, fragment, geometry, tuple(sorted((defines or {}).items())))
        cache = self._programs.setdefault(ctx, {})
        if key in cache:
            return cache[key]
        self.register_includes(ctx)
        files = {"vertex": vertex, "fragment": fragment}
        if geometry is not None:
            files["geometry"] = geometry
        sources = {f"{stage}_shader": self.assemble(name, defines) for stage, name in files.items()}
        try:
            prog = ctx.program(**sources)
        except Exception as exc:  # moderngl.Error: "GLSL Compiler failed" / "GLSL Linker failed"
            names = " + ".join(files.values())
            defs = f" with defines {dict(defines)}" if defines else ""
            raise ShaderError(
                f"shader program {names}{defs} failed to build:\n{self._explain(exc, files)}"
            ) from exc
        cache[key] = prog
        return prog


@functools.cache
def library() -> ShaderLibrary:
    """The package's shader library (``freeform/shaders``)."""
    return ShaderLibrary(importlib.resources.files("freeform.shaders"))


def program(
    ctx: moderngl.Context, vertex: str, fragment: str, defines: Defines | None = None
) -> moderngl.Program:
    """Shorthand for ``library().program(ctx, vertex, fragment, defines)``."""
    return library().program(ctx, vertex, fragment, defines)
