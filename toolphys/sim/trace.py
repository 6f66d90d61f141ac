"""`Trace`: one simulated trial, step by step, saved as parquet + npz + JSON.

Frame k is the state after k steps (frame 0 the initial state); ``table`` has one row per frame.
The target's topology may change during a run (fracture duplicates vertices), so every frame
refers to one of the registered topologies (tets + surface over that frame's vertices).

On disk (`Trace.save(folder)`): ``table.parquet`` (the per-step table), ``frames.npz`` (target
positions of every frame concatenated with offsets, the topologies concatenated with offsets,
the tool's affine DOF per frame, the tool's rest mesh, the per-vertex fields of every frame as
``field.<name>`` with offsets and a presence mask), ``meta.json`` (metadata, events and the
`Effect`, ``{"meta": …, "events": […], "effect": {…} or null}``; traces written before the effect
had its own entry hold it as ``meta["effect"]``, and load the same).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import polars as pl

from toolphys.errors import SimulationError, ToolphysError
from toolphys.kernels.affine_body import affine_vertex_positions
from toolphys.sim.effect import Effect

__all__ = ["Trace"]

_TABLE, _FRAMES, _META = "table.parquet", "frames.npz", "meta.json"


def _concat(arrays: list[np.ndarray], width: int, dtype) -> tuple[np.ndarray, np.ndarray]:
    offsets = np.zeros(len(arrays) + 1, dtype=np.int64)
    np.cumsum([len(a) for a in arrays], out=offsets[1:])
    if arrays:
        data = np.concatenate([np.asarray(a, dtype=dtype).reshape(-1, width) for a in arrays])
    else:
        data = np.zeros((0, width), dtype=dtype)
    return data, offsets


def _split(data: np.ndarray, offsets: np.ndarray) -> list[np.ndarray]:
    return [data[offsets[i] : offsets[i + 1]] for i in range(len(offsets) - 1)]


class Trace:
    """A simulated trial.

    Attributes
    ----------
    rows : list of per-frame dicts (the ``table``'s rows).  meta : JSON-able metadata (task,
    demonstration, settings, material).  events : JSON-able dicts (e.g. fracture events, each
    with its ``step``).  tool_rest, tool_faces : the tool's rest surface (tool frame, m) or None.
    effect : the trial's `Effect`, judged by the simulator at the end of the trial (None until
    then, and for a trace not made by `toolphys.simulate`).
    """

    def __init__(self, meta: dict | None = None, tool_rest=None, tool_faces=None, effect: Effect | None = None):
        self.meta = dict(meta or {})
        self.effect = effect
        self.events: list[dict] = []
        self.rows: list[dict] = []
        self.tool_rest = None if tool_rest is None else np.asarray(tool_rest, dtype=np.float64)
        self.tool_faces = None if tool_faces is None else np.asarray(tool_faces, dtype=np.int32)
        self._positions: list[np.ndarray] = []
        self._tool_q: list[np.ndarray] = []
        self._frame_topology: list[int] = []
        self._tets: list[np.ndarray] = []
        self._surfaces: list[np.ndarray] = []
        self._fields: dict[str, list[np.ndarray]] = {}
        self._table: pl.DataFrame | None = None

    # -- building ----------------------------------------------------------------------------
    def add_topology(self, tets: np.ndarray, surface: np.ndarray) -> int:
        """Register a target topology; returns its index for `append`."""
        self._tets.append(np.array(tets, dtype=np.int32))
        self._surfaces.append(np.array(surface, dtype=np.int32))
        return len(self._tets) - 1

    def append(self, row: dict, positions: np.ndarray, topology: int, tool_q: np.ndarray | None = None,
               fields: dict | None = None) -> None:
        """Add one frame: its table row, target positions (n, 3) m, topology index, tool DOF and
        per-vertex fields (name → array with one row per target vertex)."""
        if not 0 <= topology < len(self._tets):
            raise SimulationError(f"trace: topology {topology} is not registered (have {len(self._tets)})")
        needed = int(self._tets[topology].max(initial=-1)) + 1
        if positions.ndim != 2 or positions.shape[1] != 3 or positions.shape[0] < needed:
            raise SimulationError(
                f"trace: positions {positions.shape} do not cover the topology's {needed} vertices"
            )
        fields = dict(fields or {})
        for name, values in fields.items():
            if len(values) != positions.shape[0]:
                raise SimulationError(
                    f"trace: field '{name}' has {len(values)} rows for {positions.shape[0]} vertices"
                )
        names = set(self._fields) | set(fields)
        for name in names:
            frames = self._fields.setdefault(name, [None] * len(self.rows))
            frames.append(None if name not in fields else np.array(fields[name], dtype=np.float64))
        self.rows.append(dict(row))
        self._positions.append(np.array(positions, dtype=np.float64))
        self._frame_topology.append(int(topology))
        self._tool_q.append(np.zeros(12) if tool_q is None else np.array(tool_q, dtype=np.float64))
        self._table = None

    @property
    def effect(self) -> Effect | None:
        """The trial's `Effect` (pieces, fragment fractions, broken fraction, status, rule), or None."""
        return self._effect

    @effect.setter
    def effect(self, value: Effect | None) -> None:
        if value is not None and not isinstance(value, Effect):
            raise SimulationError(f"trace: effect must be an Effect or None, got {type(value).__name__}")
        self._effect = value

    # -- reading -----------------------------------------------------------------------------
    @property
    def table(self) -> pl.DataFrame:
        """The per-frame table (polars), one row per frame, in frame order."""
        if self._table is None:
            self._table = pl.DataFrame(self.rows)
        return self._table

    @property
    def n_frames(self) -> int:
        return len(self.rows)

    def _frame(self, step: int) -> int:
        n = self.n_frames
        if not -n <= step < n:
            raise SimulationError(f"trace has frames 0..{n - 1}, got step {step}")
        return step % n

    def positions(self, step: int) -> np.ndarray:
        """All target vertex positions (n, 3) at a frame (m)."""
        return self._positions[self._frame(step)]

    def topology(self, step: int) -> tuple[np.ndarray, np.ndarray]:
        """``(tets, surface)`` of the target at a frame (indices into `positions`)."""
        k = self._frame_topology[self._frame(step)]
        return self._tets[k], self._surfaces[k]

    def surface(self, step: int) -> tuple[np.ndarray, np.ndarray]:
        """``(vertices, faces)`` of the target's surface at a frame: only surface vertices, faces
        re-indexed into them (m)."""
        x = self.positions(step)
        _, surface = self.topology(step)
        used, faces = np.unique(surface, return_inverse=True)
        return x[used], faces.reshape(-1, 3).astype(np.int32)

    def vertex_field(self, step: int, name: str) -> np.ndarray | None:
        """Per-vertex field ``name`` at a frame (rows match `positions`), None when not recorded."""
        frames = self._fields.get(name)
        return None if frames is None else frames[self._frame(step)]

    @property
    def field_names(self) -> list[str]:
        """Names of the per-vertex fields recorded in at least one frame."""
        return sorted(self._fields)

    def tool_q(self, step: int) -> np.ndarray:
        """The tool's affine DOF ``(p, A)`` (12,) at a frame."""
        return self._tool_q[self._frame(step)]

    def tool_surface(self, step: int) -> tuple[np.ndarray, np.ndarray]:
        """``(vertices, faces)`` of the tool at a frame, ``x_i = A x̄_i + p`` (m)."""
        if self.tool_rest is None:
            raise SimulationError("this trace has no tool")
        return affine_vertex_positions(self.tool_q(step), self.tool_rest), self.tool_faces

    # -- files -------------------------------------------------------------------------------
    def save(self, folder) -> Path:
        """Write ``table.parquet``, ``frames.npz`` and ``meta.json`` into folder (created)."""
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        self.table.write_parquet(folder / _TABLE)
        positions, pos_offsets = _concat(self._positions, 3, np.float64)
        tets, tet_offsets = _concat(self._tets, 4, np.int32)
        surfaces, surface_offsets = _concat(self._surfaces, 3, np.int32)
        arrays = dict(
            positions=positions,
            position_offsets=pos_offsets,
            frame_topology=np.asarray(self._frame_topology, dtype=np.int64),
            tets=tets,
            tet_offsets=tet_offsets,
            surfaces=surfaces,
            surface_offsets=surface_offsets,
            tool_q=np.asarray(self._tool_q, dtype=np.float64).reshape(-1, 12),
        )
        if self.tool_rest is not None:
            arrays.update(tool_rest=self.tool_rest, tool_faces=self.tool_faces)
        for name, frames in self._fields.items():
            present = np.array([f is not None for f in frames])
            width = next(int(np.prod(f.shape[1:])) for f in frames if f is not None)
            data, offsets = _concat([f for f in frames if f is not None], width, np.float64)
            arrays[f"field.{name}"] = data.reshape(-1) if width == 1 else data
            arrays[f"field.{name}.offsets"] = offsets
            arrays[f"field.{name}.present"] = present
        np.savez_compressed(folder / _FRAMES, **arrays)
        effect = None if self.effect is None else self.effect.to_dict()
        info = {"meta": self.meta, "events": self.events, "effect": effect}
        (folder / _META).write_text(json.dumps(info, indent=2, default=_json))
        return folder

    @classmethod
    def load(cls, folder) -> Trace:
        """Read a trace written by `save`; `SimulationError` naming the file when it is corrupt."""
        folder = Path(folder)
        for name in (_TABLE, _FRAMES, _META):
            if not (folder / name).is_file():
                raise SimulationError(f"trace folder {folder} has no {name}")
        try:
            table = pl.read_parquet(folder / _TABLE)
        except Exception as exc:
            raise SimulationError(f"trace table {folder / _TABLE} cannot be read: {exc}") from exc
        try:
            info = json.loads((folder / _META).read_text())
        except json.JSONDecodeError as exc:
            raise SimulationError(f"trace metadata {folder / _META} is not valid JSON: {exc}") from exc
        try:
            with np.load(folder / _FRAMES, allow_pickle=False) as data:
                arrays = {k: data[k] for k in data.files}
        except Exception as exc:
            raise SimulationError(f"trace frames {folder / _FRAMES} cannot be read: {exc}") from exc
        required = ("positions", "position_offsets", "frame_topology", "tets", "tet_offsets", "surfaces",
                    "surface_offsets", "tool_q")
        missing = [k for k in required if k not in arrays]
        if missing:
            raise SimulationError(f"trace frames {folder / _FRAMES} lack arrays {missing}")
        meta = info.get("meta", {})
        effect = info["effect"] if "effect" in info else meta.pop("effect", None)  # older traces: in meta
        try:
            effect = None if effect is None else Effect.from_dict(effect)
        except ToolphysError as exc:
            raise SimulationError(f"trace metadata {folder / _META}: {exc}") from exc
        trace = cls(meta, arrays.get("tool_rest"), arrays.get("tool_faces"), effect)
        trace.events = list(info.get("events", []))
        trace._tets = _split(arrays["tets"], arrays["tet_offsets"])
        trace._surfaces = _split(arrays["surfaces"], arrays["surface_offsets"])
        trace._positions = _split(arrays["positions"], arrays["position_offsets"])
        trace._frame_topology = [int(k) for k in arrays["frame_topology"]]
        trace._tool_q = list(arrays["tool_q"])
        for key in arrays:
            if key.startswith("field.") and not key.endswith((".offsets", ".present")):
                stored = iter(_split(arrays[key], arrays[f"{key}.offsets"]))
                trace._fields[key[len("field."):]] = [next(stored) if p else None for p in arrays[f"{key}.present"]]
        trace.rows = table.to_dicts()
        trace._table = table
        if not (len(trace._positions) == len(trace.rows) == len(trace._frame_topology) == len(trace._tool_q)):
            raise SimulationError(
                f"trace {folder}: {len(trace.rows)} table rows but {len(trace._positions)} frames of positions"
            )
        return trace


def _json(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return str(value)
