"""freeform.engine.memory: a process's own peak, not the one Linux carries across exec from a big
parent (the exhibition's memory test, the bench's subprocess rows)."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from freeform.engine.memory import peak_mb, rss_mb

from helpers import REPO

ROOT = REPO
CHILD = (
    "import resource; from freeform.engine.memory import peak_mb; "
    "print(peak_mb(), resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)"
)


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="Linux /proc")
def test_a_child_of_a_big_process_reports_its_own_peak():
    big = np.ones(400 * 2**20, np.uint8)  # 400 MiB, touched
    assert rss_mb() > 400 and peak_mb() > 400
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, "-c", CHILD], env=env, capture_output=True, text=True)
    own, carried = (float(v) for v in out.stdout.split())
    del big
    assert own < 200, own  # a Python with numpy: tens of MiB
    # the control: getrusage's figure carries the parent's memory across exec (when the
    # child was started by vfork or fork from this process, as subprocess does)
    assert carried > 400, carried
