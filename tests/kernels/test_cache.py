"""The kernels' numba caches are dropped together when any kernel source changes (numba itself
invalidates a cached function only when its own file changes)."""

import os
import subprocess
import sys

_PROBE = """
import sys
from pathlib import Path
import toolphys.kernels as k
from toolphys.kernels.barrier import barrier
barrier(1e-6, 1e-4)
root = k.cache_folders()[0]
print(sorted(p.name for p in root.glob("barrier*.nbi")))
(root / "toolphys-kernels.sha256").write_text("stale")
print(k.drop_stale_caches(), sorted(p.name for p in root.glob("barrier*.nb?")), k.drop_stale_caches())
"""


def test_caches_are_where_numba_writes_them_and_a_stale_stamp_drops_them(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    run = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True, env=env, check=False)
    assert run.returncode == 0, run.stderr[-2000:]
    written, dropped = run.stdout.strip().splitlines()
    assert written.startswith("['barrier.") and written != "[]"  # numba wrote its index where we look
    assert dropped == "True [] False"  # a changed stamp drops the caches; the new stamp then holds
