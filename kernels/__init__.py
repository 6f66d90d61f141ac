"""Numba-jitted numerics (imported as ``toolphys.kernels``): arrays in, arrays out, no I/O.

Modules, one concept each, named after ipc-toolkit's: ``distance`` (squared primitive
distances, gradients, Hessians), ``distance_type``, ``barrier`` (the scalar log barrier),
``broad_phase`` (boxes, spatial hash), ``candidates`` (pairs the broad phase keeps),
``collisions`` (the active set and each collision's distance), ``barrier_potential``,
``ccd`` (per pair), ``collision_ccd`` (collision-free step size of a mesh), ``proximity``
(minimum distance, intersections), ``intersection`` (per pair), ``friction``, ``elasticity``
(Neo-Hookean), ``affine_body``, ``assembly``, ``fracture``, ``psd``, ``lumped_mass``,
``stress_measures``.

One exception to "no I/O", on import: numba (0.68) invalidates a cached function only when its
own file changes, not when a kernel it calls in another file does, so after an edit of
``distance/affine_projection.py`` the cached collision kernels ran the old distance
(measured: 4.6e-6 D² off where the edited code gives 6e-18). `drop_stale_caches` therefore
drops the caches of the whole package together whenever any of its sources (every ``*.py``
under this folder, a new module included) changed.
"""

import hashlib
import os
from pathlib import Path

__all__ = ["drop_stale_caches", "cache_folders"]

_ROOT = Path(__file__).resolve().parent
_STAMP = "toolphys-kernels.sha256"


def cache_folders() -> list[Path]:
    """Where numba keeps the caches of this package's source folders: ``<folder>/__pycache__``,
    or with ``$NUMBA_CACHE_DIR`` ``$NUMBA_CACHE_DIR/<folder name>_<SHA-1 of its absolute path>``
    (numba 0.68's layout; a test holds it to where numba writes)."""
    folders = sorted({p.parent for p in _ROOT.rglob("*.py")})
    cache_dir = os.environ.get("NUMBA_CACHE_DIR")
    if not cache_dir:
        return [f / "__pycache__" for f in folders]
    return [Path(cache_dir) / f"{f.name}_{hashlib.sha1(str(f).encode()).hexdigest()}" for f in folders]


def drop_stale_caches() -> bool:
    """Delete every numba cache file (``*.nbi``, ``*.nbc``) of the package when the SHA-256 of its
    sources differs from the one stamped beside them; returns whether it did."""
    digest = hashlib.sha256()
    for file in sorted(_ROOT.rglob("*.py")):
        digest.update(file.relative_to(_ROOT).as_posix().encode() + b"\0" + file.read_bytes())
    folders = cache_folders()
    stamp = folders[0] / _STAMP
    if stamp.is_file() and stamp.read_text() == digest.hexdigest():
        return False
    for folder in folders:
        for cached in (*folder.glob("*.nbi"), *folder.glob("*.nbc")):
            cached.unlink(missing_ok=True)
    try:
        stamp.parent.mkdir(parents=True, exist_ok=True)
        stamp.write_text(digest.hexdigest())
    except OSError:  # a read-only install: numba cannot cache there either
        pass
    return True


drop_stale_caches()
