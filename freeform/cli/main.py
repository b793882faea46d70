"""The `freeform` command (docs/formats.md, the README): its command table, one-line errors and
exit statuses.

Every error the program expects (bad complex, bad parameter, unreadable file, missing GL) is
printed as one line naming what is wrong and where, with exit status 2; nothing is half-written.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings

from freeform import __version__
from freeform.cli import bench, export, gallery, quality, render, video, view
from freeform.cli.args import Parser, UsageError, check_outputs, design_options, flag_names
from freeform.cli.progress import run_reporting
from freeform.engine.errors import FreeformError, ParameterError, cut
from freeform.engine.io.atomic import cleanup_on_signals

#: the subcommands, in the order ``freeform --help`` lists them: each module has
#: ``add_command(subparsers, design_options)``, which sets its ``func``
COMMANDS = (render, export, bench, view, quality, video, gallery)


def build_parser() -> argparse.ArgumentParser:
    opts = design_options()
    names = ", ".join(c.__name__.rsplit(".", 1)[1] for c in COMMANDS)
    p = Parser(
        prog="freeform",
        description=f"Freeform Islamic geometric patterns (Lin & Kaplan): {names}. "
        "'freeform COMMAND --help' lists a command's options.",
    )
    p.add_argument("--version", action="version", version=f"freeform {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.add_command(sub, opts)
    return p


def main(argv: list[str] | None = None) -> int:
    """Run the command; every error is one line on stderr: status 2 for bad input (the line
    names what and where), 1 for an internal error (a bug: the line says so; set
    FREEFORM_DEBUG=1 for the traceback). No numpy warning is printed."""
    args = list(sys.argv[1:] if argv is None else argv)
    with cleanup_on_signals(), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            parser = build_parser()
            a, extra = parser.parse_known_args(_values_joined(args, parser))
            if extra:
                raise _unknown_arguments(parser, a, extra)
            check_outputs(a)  # no output is an input, before any work
            import numpy as np  # after the parse: --help and --version print without numpy

            with np.errstate(all="ignore"):
                rc = run_reporting(a)  # progress on stderr as the flags ask
            for note in getattr(a, "notes", ()):
                print(note, file=sys.stderr)
            return rc
        except ParameterError as e:  # a record names the parameter; here it is named by its flag
            _error(str(e.named(flag_names())))
            return 2
        except (FreeformError, FileNotFoundError) as e:
            _error(str(e))
            return 2
        except OSError as e:  # a file named on the command line: too long a name, unreadable
            where = cut(e.filename) if e.filename else "input"
            _error(f"{where}: {e.strerror or type(e).__name__}")
            return 2
        except RecursionError:
            _error("the input is nested too deeply")
            return 2
        except MemoryError:
            _error("out of memory (see the README's Limits for sizes that fit)")
            return 2
        except KeyboardInterrupt:
            return 130
        except SystemExit as e:  # --help, --version, or SIGTERM (fileio.cleanup_on_signals)
            return e.code if isinstance(e.code, int) else 0
        except Exception as e:
            if os.environ.get("FREEFORM_DEBUG"):
                raise
            _error(f"internal error (a bug; FREEFORM_DEBUG=1 shows where): {type(e).__name__}: {e}")
            return 1


def _unknown_arguments(parser: argparse.ArgumentParser, a, extra: list[str]) -> UsageError:
    """The one-line error for arguments no option takes: the nearest option's name for a
    misspelt one, and the command's own help to read."""
    import difflib

    sub = next(
        act for act in parser._actions if isinstance(act, argparse._SubParsersAction)
    ).choices[a.command]
    known = [o for act in sub._actions for o in act.option_strings if o.startswith("--")]
    word = next((x.split("=", 1)[0] for x in extra if x.startswith("-")), None)
    near = difflib.get_close_matches(word, known, n=2, cutoff=0.6) if word else []
    hint = f"; did you mean {' or '.join(near)}?" if near else ""
    return UsageError(
        f"freeform {a.command}: unrecognized arguments: {' '.join(extra)}{hint} "
        f"(see freeform {a.command} --help)"
    )


#: the most characters of an error line after ``freeform: error: ``
ERROR_CHARS = 320  # room for the longest list of choices (the generators: about 250)


def _error(message: str) -> None:
    """One line, whatever the message holds: newlines escaped, very long words cut, and the
    line cut to ERROR_CHARS (its start names what is wrong and where)."""
    words = []
    for w in message.replace("\r", "\\r").replace("\n", "\\n").split(" "):
        words.append(w if len(w) <= 100 else f"{w[:60]}…({len(w)} chars)")
    line = " ".join(words).removeprefix("freeform: ")
    if len(line) > ERROR_CHARS:
        line = line[: ERROR_CHARS - 1] + "…"
    print(f"freeform: error: {line}", file=sys.stderr)


def _values_joined(args: list[str], parser: argparse.ArgumentParser) -> list[str]:
    """``--tau -1`` → ``--tau=-1``: a value that starts with '-' (a negative number, ``-1x5``)
    is taken as the option's value, to be range-checked, instead of an unknown option."""
    takes, known = set(), set()
    stack = [parser]
    while stack:
        p = stack.pop()
        for act in p._actions:
            known.update(act.option_strings)
            if act.option_strings and act.nargs is None:
                takes.update(act.option_strings)
            if isinstance(act, argparse._SubParsersAction):
                stack.extend(act.choices.values())
    out, i = [], 0
    while i < len(args):
        tok = args[i]
        if tok == "--":
            out += args[i:]
            break
        if (
            tok in takes
            and i + 1 < len(args)
            and args[i + 1].startswith("-")
            and args[i + 1] not in known
            and args[i + 1].split("=", 1)[0] not in known
        ):
            out.append(f"{tok}={args[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out
