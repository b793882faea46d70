"""Each fuzz case in a process of its own, so that its time and memory are its own.

A server process imports the CLI once (``python case_process.py``, started by
:class:`CaseServer`) and then, for every case it is sent, forks a child that runs
``freeform.cli.main.main(argv)`` with stdout and stderr captured and exits. The server waits for
that child with ``os.wait4``, whose resource usage is the child's alone: ``ru_maxrss`` is the
peak resident memory of the case's own process (what it inherited from the server, about the
size of the imported CLI, plus what the case allocated), never a high-water mark left by an
earlier case, as the test process's own ``ru_maxrss`` would be. A child that runs past its time
is killed, so a hang is a failed case rather than a hung suite.

Protocol: one JSON object a line. Request ``{"argv": [...], "cwd": DIR, "timeout": S,
"fault": NAME | null}``; reply ``{"rc", "stdout", "stderr", "seconds", "peak_bytes",
"start_bytes", "timed_out"}``. ``fault`` injects a defect into the child before it runs the
case (:data:`FAULTS`), for the harness's own controls.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import select
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import TextIO

from freeform.engine.errors import ParameterError

REPO = Path(__file__).resolve().parents[2]


def _vm_rss_bytes() -> int:
    """This process's resident memory now (``VmRSS`` of /proc/self/status), bytes."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) * 1024
    return 0


def _boom(command):
    def cmd(a):
        raise RuntimeError("boom")

    command.cmd_export = cmd


def _two_lines(command):
    def cmd(a):
        print("freeform: note: one", file=sys.stderr)
        raise ParameterError("two")

    command.cmd_export = cmd


def _leaves_a_file(command):
    def cmd(a):
        Path("half.json").write_text("{")
        raise ParameterError("left a file")

    command.cmd_export = cmd


def _allocates(command, mib: int = 400):
    """The case first touches ``mib`` MiB of its own (a stand-in for a size the limits missed)."""
    import numpy as np

    block = np.ones(mib * 2**20 // 8)
    run = command.cmd_export

    def cmd(a):
        assert block.sum() > 0
        return run(a)

    command.cmd_export = cmd


def _changes_an_input(command):
    """The case succeeds, and rewrites a file that was there before it (``in.json``)."""
    run = command.cmd_export

    def cmd(a):
        rc = run(a)
        Path("in.json").write_text("changed")
        return rc

    command.cmd_export = cmd


def _hangs(command):
    def cmd(a):
        time.sleep(3600)

    command.cmd_export = cmd


#: defects a control can inject into a case's child (``fault`` of a request)
FAULTS = {
    "boom": _boom,
    "two-lines": _two_lines,
    "leaves-a-file": _leaves_a_file,
    "allocates": _allocates,
    "changes-an-input": _changes_an_input,
    "hangs": _hangs,
}


def _child(request: dict, out_fd: int) -> None:
    """In the forked child: run the case, write the reply's first part to ``out_fd``, exit."""
    null = os.open(os.devnull, os.O_RDWR)
    for fd in (0, 1, 2):  # nothing a case writes below Python reaches the server's pipes
        os.dup2(null, fd)
    os.chdir(request["cwd"])
    start = _vm_rss_bytes()
    import freeform.cli.export
    import freeform.cli.main as cli

    if request.get("fault"):  # the export command's function, as its parser is built
        FAULTS[request["fault"]](freeform.cli.export)
    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = cli.main(request["argv"])
    seconds = time.perf_counter() - t0
    reply = {
        "rc": rc,
        "stdout": out.getvalue(),
        "stderr": err.getvalue(),
        "seconds": seconds,
        "start_bytes": start,
    }
    with os.fdopen(out_fd, "w") as f:
        f.write(json.dumps(reply))
    os._exit(0)


def _read_until(fd: int, deadline: float) -> tuple[bytes, bool]:
    """Everything ``fd`` gives until EOF, or what came before ``deadline`` (then True)."""
    chunks = []
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            return b"".join(chunks), True
        ready, _, _ = select.select([fd], [], [], left)
        if ready:
            chunk = os.read(fd, 1 << 16)
            if not chunk:
                return b"".join(chunks), False
            chunks.append(chunk)


def _run_one(request: dict) -> dict:
    """Fork a child for one case, wait for it alone, and reply with its own peak memory."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(r)
        try:
            _child(request, w)
        finally:
            os._exit(70)  # the child never returns into the server's loop
    os.close(w)
    data, timed_out = _read_until(r, time.monotonic() + request["timeout"])
    os.close(r)
    if timed_out:
        os.kill(pid, signal.SIGKILL)
    _, status, usage = os.wait4(pid, 0)
    reply = {"rc": None, "stdout": "", "stderr": "", "seconds": None, "start_bytes": 0}
    if data and not timed_out:
        reply.update(json.loads(data))
    elif not timed_out:
        reply["stderr"] = f"(the case's process died: wait status {status})"
    reply["timed_out"] = timed_out
    reply["peak_bytes"] = usage.ru_maxrss * 1024  # Linux reports KiB
    return reply


#: run once in the server before it forks any case: what every child then inherits warm (the
#: commands' own imports, the compiled kernels' first calls); nothing here makes a GL context,
#: which a forked child could not use
WARM_UP = (
    ["export", "--points", "40", "-o", "design.json"],
    ["export", "--complex", "design.json", "-o", "again.json"],
    ["render", "--complex", "grid-gadgets", "--grid", "4x4", "-o", "design.svg"],
    ["render", "--complex", "torus-hex", "--grid", "4x4", "--periods", "2x2", "-o", "t.svg"],
    ["quality", "--points", "40", "--tau-sweep", "0.7:0.9:0.1", "--json", "quality.json"],
)


def _warm_up() -> None:
    import tempfile

    import freeform.cli.main as cli

    here = os.getcwd()
    with tempfile.TemporaryDirectory() as tmp, contextlib.redirect_stdout(io.StringIO()):
        os.chdir(tmp)
        try:
            for argv in WARM_UP:
                with contextlib.redirect_stderr(io.StringIO()):
                    rc = cli.main(argv)
                if rc != 0:
                    raise RuntimeError(f"the warm-up case {argv} failed with status {rc}")
        finally:
            os.chdir(here)


def serve(requests: TextIO, replies: TextIO) -> None:
    """The server's loop: one reply line per request line, until EOF."""
    _warm_up()
    replies.write("ready\n")
    replies.flush()
    for line in requests:
        replies.write(json.dumps(_run_one(json.loads(line))) + "\n")
        replies.flush()


class CaseServer:
    """The client: a running server (see the module docstring) and :meth:`run`."""

    def __init__(self) -> None:
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO), env.get("PYTHONPATH")) if p)
        self.proc = subprocess.Popen(
            [sys.executable, __file__],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=env,
        )
        ready = self.proc.stdout.readline()
        if ready != "ready\n":
            raise RuntimeError(f"the case server did not start: {ready!r}")

    def run(self, argv: list[str], cwd: Path, timeout: float, fault: str | None = None) -> dict:
        """Run one case (the reply of the module docstring)."""
        request = {"argv": argv, "cwd": str(cwd), "timeout": timeout, "fault": fault}
        self.proc.stdin.write(json.dumps(request) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError(f"the case server stopped (status {self.proc.poll()})")
        return json.loads(line)

    def close(self) -> None:
        self.proc.stdin.close()
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.proc.stdout.close()


if __name__ == "__main__":
    # replies go out on a copy of stdout; fd 1 itself points at stderr from here on, so that
    # nothing printed by an import can break the protocol
    replies = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    serve(sys.stdin, replies)


def export_designs(folder, table: dict[str, list[str]], into: dict[str, dict]) -> dict[str, dict]:
    """Each design of ``table`` (name → ``freeform export`` arguments) exported into ``folder``
    and read back into ``into`` (a module's dict, which its hypothesis cases read by name), in
    this process; ``into`` is returned."""
    from freeform.cli.main import main

    for name, args in table.items():
        path = folder / f"{name}.json"
        assert main(["export", *args, "-o", str(path)]) == 0
        into[name] = json.loads(path.read_text())
    return into
