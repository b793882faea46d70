"""The shader loader and the shader files' documented headers."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from freeform.render.errors import RenderError, ShaderError
from freeform.render.gl.renderer import PROGRAMS
from freeform.render.gl.shaders import SNIPPET_SUFFIX, STAGE_SUFFIXES, ShaderLibrary, library

from helpers import REPO

SHADER_DIR = REPO / "freeform" / "shaders"
DECL = re.compile(
    r"^\s*(?:flat\s+|smooth\s+|noperspective\s+)?(in|out|uniform)\s+\w+\s+(\w+)", re.M
)


def test_loader_finds_every_shader_file() -> None:
    on_disk = sorted(
        p.name for p in SHADER_DIR.iterdir() if p.suffix in (*STAGE_SUFFIXES, SNIPPET_SUFFIX)
    )
    assert list(library().names) == on_disk
    assert {"view", "stroke"} <= set(library().snippets)
    for name in on_disk:
        assert library().source(name) == (SHADER_DIR / name).read_text(encoding="utf-8")
    assert library().source("view.glsl") is library().source("view.glsl")  # cached


def _header(text: str) -> list[str]:
    lines = text.split("\n")
    if lines[0].startswith("#version"):
        lines = lines[1:]
    header = []
    for line in lines:
        if not line.startswith("//"):
            break
        header.append(line)
    return header


def _section(header: list[str], title: str) -> dict[str, str]:
    """Entries of the 'Inputs:' / 'Outputs:' section: name → rest of the entry line."""
    entries: dict[str, str] = {}
    inside = False
    for line in header:
        body = line[2:]
        if re.match(r"^ ?\w[\w ()]*:\s*$", body) or re.match(r"^ (Inputs|Outputs)", body):
            inside = body.strip().startswith(title)
            continue
        m = re.match(r"^\s{2,}(\w[\w\[\](), ]*?)\s{2,}(\S.*)$", body)
        if inside and m:
            for name in m.group(1).split(","):
                entries[name.strip().split("(")[0]] = m.group(2)
    return entries


@pytest.mark.parametrize("name", library().names)
def test_header_names_every_input_and_output_with_units(name: str) -> None:
    text = library().source(name)
    if name.endswith(STAGE_SUFFIXES):
        assert text.startswith("#version 330 core\n"), "#version must be line 1"
    header = _header(text)
    assert header and name in header[0], "the header opens by naming the file"
    inputs, outputs = _section(header, "Inputs"), _section(header, "Outputs")
    assert outputs, "the header must name the outputs"
    for kind, ident in DECL.findall(text):
        where = outputs if kind == "out" else inputs
        assert ident in where, f"{name}: {kind} {ident} is not named in the header"
        assert re.search(r"\[[^\]]+\]", where[ident]), f"{name}: {ident} has no [unit]"
    for entries in (inputs, outputs):
        for ident, rest in entries.items():
            assert re.search(r"\[[^\]]+\]", rest), f"{name}: {ident} has no [unit]"


def _snippets(name: str) -> list[str]:
    """The snippets a shader file pulls in, directly or through others, first seen first."""
    out: list[str] = []
    todo = [name]
    while todo:
        for inc in re.findall(r'^\s*#\s*include\s+"([^"]+)"', library().source(todo.pop()), re.M):
            if inc + SNIPPET_SUFFIX not in out:
                out.append(inc + SNIPPET_SUFFIX)
                todo.append(inc + SNIPPET_SUFFIX)
    return out


@pytest.mark.parametrize("name", [n for n in library().names if n.endswith(STAGE_SUFFIXES)])
def test_a_stage_header_names_the_uniforms_its_snippets_bring(name: str) -> None:
    """A stage's inputs include the uniforms declared in the snippets it includes (``view``'s
    transform, ``globe``'s projection, ``stroke``'s cap): its header names each, with a unit,
    so that the header alone says what a program of it must be given."""
    inputs = _section(_header(library().source(name)), "Inputs")
    for snippet in _snippets(name):
        for kind, ident in DECL.findall(library().source(snippet)):
            if kind == "uniform":
                assert ident in inputs, f"{name}: {ident} ({snippet}) is not named in the header"
                assert re.search(r"\[[^\]]+\]", inputs[ident]), f"{name}: {ident} has no [unit]"


def test_defines_go_after_version_with_line_directive() -> None:
    src = library().assemble("pattern.frag", {"BANDS": True, "MAX_FILLS": 8})
    lines = src.split("\n")
    assert lines[:4] == ["#version 330 core", "#define BANDS 1", "#define MAX_FILLS 8", "#line 2 0"]
    with pytest.raises(ShaderError):
        library().assemble("pattern.frag", {"not valid": 1})


def _write(tmp: Path, files: dict[str, str]) -> ShaderLibrary:
    for fname, body in files.items():
        (tmp / fname).write_text(body)
    return ShaderLibrary(tmp)


OK_VERT = "#version 330 core\n// ok.vert\nvoid main() { gl_Position = vec4(0.0); }\n"


def test_compile_error_names_the_file_and_line(ctx, tmp_path) -> None:
    lib = _write(
        tmp_path,
        {
            "ok.vert": OK_VERT,
            "helper.glsl": "// helper.glsl\nfloat helper(float x) { return x; }\n",
            "broken.frag": (
                '#version 330 core\n// broken.frag\n#include "helper"\n'
                "out vec4 c;\nvoid main() {\n    c = vec4(helper(1.0));\n"
                "    undeclared_thing = 2.0;\n}\n"
            ),
        },
    )
    with pytest.raises(ShaderError) as info:
        lib.program(ctx, "ok.vert", "broken.frag", {"SOME_VARIANT": 1})
    message = str(info.value)
    assert "broken.frag:7:" in message, message  # line 7 of the file, despite define + include
    assert "undeclared_thing" in message and "SOME_VARIANT" in message


def test_error_inside_an_include_names_the_snippet(ctx, tmp_path) -> None:
    lib = _write(
        tmp_path,
        {
            "ok.vert": OK_VERT,
            "helper.glsl": "// helper.glsl\n\nfloat helper(float x) { return x + nope; }\n",
            "uses.frag": (
                '#version 330 core\n// uses.frag\n#include "helper"\nout vec4 c;\n'
                "void main() { c = vec4(helper(1.0)); }\n"
            ),
        },
    )
    with pytest.raises(ShaderError) as info:
        lib.program(ctx, "ok.vert", "uses.frag")
    assert "helper.glsl:3:" in str(info.value), str(info.value)


def test_unknown_include_and_missing_file(tmp_path) -> None:
    lib = _write(tmp_path, {"a.frag": '#version 330 core\n#include "nothere"\n'})
    with pytest.raises(ShaderError, match=r"a.frag:2: unknown include"):
        lib.assemble("a.frag")
    with pytest.raises(ShaderError, match="no shader file"):
        lib.source("missing.frag")


@pytest.mark.parametrize("vert, frag, defines", PROGRAMS)
def test_every_package_program_builds_and_is_cached(ctx, vert, frag, defines) -> None:
    """Each program the renderer can ask for (the main pattern strokes in every variant, the
    fills, the composite and the background) compiles and links without a GL error."""
    lib = library()
    assert ctx.error == "GL_NO_ERROR"
    prog = lib.program(ctx, vert, frag, defines)
    assert ctx.error == "GL_NO_ERROR"
    assert lib.program(ctx, vert, frag, defines) is prog
    assert len(list(prog)) > 0  # something is declared and used (not optimised to nothing)


def test_every_shader_file_is_in_a_program() -> None:
    """No stage file ships unused, and none the renderer uses is left out of PROGRAMS."""
    used = {name for vert, frag, _ in PROGRAMS for name in (vert, frag)}
    stages = {n for n in library().names if n.endswith(STAGE_SUFFIXES)}
    assert used == stages, (stages - used, used - stages)
    assert {d.get("BANDS") for v, f, d in PROGRAMS if f == "pattern.frag"} == {0, 1}


def test_renderer_builds_only_listed_programs(ctx) -> None:
    from freeform.render.gl.offscreen import renderer_for

    renderer = renderer_for(ctx)
    with pytest.raises(RenderError, match="not in PROGRAMS"):
        renderer.program("pattern.vert", "pattern.frag", {"BANDS": 1, "COVERAGE": 1})
    assert renderer.program(*PROGRAMS[1]) is library().program(ctx, *PROGRAMS[1])
