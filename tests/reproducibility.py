"""The README's reproducibility promise, as the tests check it.

On one machine the same inputs give bit-identical outputs. Across machines (another CPU, libm or
BLAS) a generated float may differ in its last bits, so shipped files are compared with what this
machine regenerates within ``RTOL`` relative and ``ATOL`` absolute (SI units), structure, integers
and strings exactly.
"""

import numpy as np
import pytest

RTOL = 1e-12
ATOL = 1e-12


def assert_reproduced(again, shipped, path="value"):
    """``again`` equals ``shipped`` up to the cross-machine tolerance: dicts and lists recursively,
    floats and float arrays within ``RTOL``/``ATOL``, everything else exactly."""
    if isinstance(shipped, dict):
        assert again.keys() == shipped.keys(), path
        for key in shipped:
            assert_reproduced(again[key], shipped[key], f"{path}.{key}")
    elif isinstance(shipped, (list, tuple)):
        assert len(again) == len(shipped), path
        for i, (x, y) in enumerate(zip(again, shipped, strict=True)):
            assert_reproduced(x, y, f"{path}[{i}]")
    elif isinstance(shipped, np.ndarray) and shipped.dtype.kind == "f":
        np.testing.assert_allclose(again, shipped, rtol=RTOL, atol=ATOL, err_msg=path)
    elif isinstance(shipped, float):
        assert again == pytest.approx(shipped, rel=RTOL, abs=ATOL), path
    elif isinstance(shipped, np.ndarray):
        np.testing.assert_array_equal(again, shipped, err_msg=path)
    else:
        assert again == shipped, path
