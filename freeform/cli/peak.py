"""``python -m freeform.cli.peak ARGS``: ``freeform ARGS``, then its own peak resident memory
on stderr's last line (``peak_mb X``).

A parent's ``wait4`` rusage would not do for the bench: Linux carries ``ru_maxrss`` across
``exec``, so a command started by a bench process that has grown big reports the bench's
memory as its own (:mod:`freeform.engine.memory`).
"""

from __future__ import annotations

import sys


def main(argv: list[str]) -> int:
    from freeform.cli.main import main as freeform_main
    from freeform.engine.memory import peak_mb

    try:
        status = freeform_main(argv)
    finally:
        print(f"peak_mb {peak_mb():.1f}", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
