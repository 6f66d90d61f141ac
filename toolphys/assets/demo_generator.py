"""Human-like demonstrations, seeded: hammer swings onto the walnut, knife chops into the carrot.

The swing
---------
A person strikes by rotating the forearm and hand about the elbow and wrist; we model that as a
rotation about one fixed pivot ``P`` (the combined elbow–wrist centre) in a vertical plane
through the target. The plane's horizontal direction is the *heading* ``u``; the pivot sits at the
height of the contact point ``c``, a distance ``R`` (0.30–0.45 m, forearm + hand) behind it:
``P = c − R u``. The tool's strike point (the centre of its ``human_strike`` part) moves on the
arc ``S(φ) = P + R (cos φ u + sin φ ẑ)``: raised at ``φ = Φ`` (the swing angle), at the contact
point ``c`` at ``φ = 0`` moving straight down, then on to ``φ_end = −arcsin(c_z / R)`` where it
reaches the table plane (the follow-through: the commanded path goes through the target and the
simulator's grip spring lets contact push the tool back).

The tool turns with the arc: ``R_tool(φ) = Rot(w, φ) · R_tilt · R_0`` about ``w = u × ẑ``, where
``R_0`` points the strike part's outward normal straight down (−ẑ) and the tool's long axis along
``u`` (radially out from the pivot), and ``R_tilt`` is a fixed tilt (rotations about ``w`` and
``u``: a few degrees for the hammer; for the knife, the roll of its blade about the edge). The
tool-frame origin is ``S(φ) − R_tool(φ) s`` with ``s`` the strike point in the tool frame, so the
strike point follows the arc exactly whatever the tilt.

Speed profile: minimum jerk, ``σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵``. The approach is the first half of a
minimum-jerk move from ``Φ`` to ``−Φ``, so contact comes at its bell-shaped speed peak,
``|φ̇| = ω_c = 15Φ / (8 t_s)`` after ``t_s`` seconds; we sample the strike speed ``V`` and set
``t_s = 15ΦR / (8V)`` (``Φ`` adjusted when ``t_s`` leaves [0.15, 0.8] s). The follow-through is the
second half of a minimum-jerk move through ``φ_end`` at the same peak speed. The person holds the
raised pose before the swing and the final pose after it; the contact time ``t_contact`` falls
on a sample of the 90 Hz (VIVE tracker) grid, and the record lasts 0.6–1.2 s.

Tasks
-----
* ``walnut`` (hammer): heading within ±15° of +x (along the walnut's long axis), ``V`` uniform in
  0.5–5 m/s, ``Φ`` in 0.8–1.6 rad, contact a few mm (≤ 3 mm) off the top centre of the walnut
  mesh (the surface point straight above), tilt ±6° about ``w`` and ``u``.
* ``carrot`` (knife): the swing plane is across the carrot, heading +y within ±3° (so the
  edge runs along ``u``, across the carrot, and the blade plane is the cut plane ``x = x_cut``
  when the knife is upright); the misalignment is a roll ``β`` of the blade about its edge (about
  ``u``, the second tilt angle), uniform in 0°–60° of either sign: the edge still meets the
  carrot first, but the blade's flat leans ``β`` out of the cut plane and leads more and more as
  ``β`` grows (the paper's ``d_tool``, the angle between the edge's outward normal and the
  velocity, is ``|β|`` at contact, and so is the blade angle up to the heading jitter);
  ``V`` in 0.2–2 m/s, ``Φ`` in 0.3–0.9 rad, no tilt about ``w``, ``x_cut`` in −60…+5 mm
  along the carrot (crown at −x; the smaller piece of a cut holds 15–45 % of the carrot: the
  paper's task is cutting the carrot in half), at the top of the carrot.

Observed effect
---------------
The label stands in for what the person saw (the paper had people judge); the rule and its
thresholds are the task's data, ``data/demos/<task>/labels.toml``:

* walnut: by strike speed, ``uncracked`` below 1.5 m/s, ``cracked`` up to 3.5 m/s, ``smashed``
  above (keys ``thresholds`` and ``effects``);
* carrot: ``cut`` when the blade angle (between the blade plane and the cut plane) is below
  ``max_blade_angle`` (30°: a blade leaning less than that makes a slanted cut, one rolled further
  presses its flat on the carrot) and the speed at least ``min_speed`` (0.3 m/s: a slower chop is a
  press that has not reached the board 0.2 s after contact, the simulated window), ``uncut``
  otherwise.

Each demonstration's ``meta`` records ``t_contact`` (s), ``strike_speed`` (m/s),
``contact_point`` (m), ``strike_direction``, ``strike_point_tool`` (m, tool frame),
``d_tool`` (rad, angle between the strike part's normal and the velocity), ``swing_radius`` (m),
``swing_angle`` (rad), ``heading`` (rad), ``tilt`` (rad), ``roll`` (rad, the blade's roll
about its edge, carrot), ``blade_angle`` (rad, carrot),
``seed`` and ``index``.
"""

from __future__ import annotations

import tomllib
import zlib

import numpy as np
from scipy.spatial.transform import Rotation

from toolphys.assets.demos import demos_dir
from toolphys.assets.types import Demonstration
from toolphys.errors import AssetError

__all__ = [
    "generate_demos",
    "generate_demo",
    "load_label_rule",
    "observed_effect",
    "minimum_jerk",
    "surface_top",
    "TRACKER_RATE",
]

TRACKER_RATE = 90.0  # Hz, HTC VIVE tracker
SWING_TIME = (0.15, 0.8)  # s, allowed approach durations
HOLD_BEFORE = (0.05, 0.15)  # s
DURATION = (0.6, 1.2)  # s, whole record
AFTER_CONTACT = 0.2  # s recorded at least after contact (the simulated window)

#: per task: tool, target, ranges of the sampled swing parameters
TASKS = {
    "walnut": {
        "tool": "hammer",
        "target": "walnut",
        "speed": (0.5, 5.0),
        "radius": (0.30, 0.45),
        "swing_angle": (0.8, 1.6),
        "heading": np.radians(15.0),
        "offset": 3e-3,
        "tilt": np.radians(6.0),
    },
    "carrot": {
        "tool": "knife",
        "target": "carrot",
        "speed": (0.2, 2.0),
        "radius": (0.30, 0.45),
        "swing_angle": (0.3, 0.9),
        "heading": np.radians(3.0),
        "roll": np.radians(60.0),
        "cut_range": (-0.060, 0.005),
        "offset": 2e-3,
    },
}


def minimum_jerk(tau):
    """Minimum-jerk progress ``σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵`` on ``τ ∈ [0, 1]`` (clipped outside)."""
    tau = np.clip(tau, 0.0, 1.0)
    return tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)


def load_label_rule(task: str) -> dict:
    """The observed-effect rule of a task, ``data/demos/<task>/labels.toml``."""
    path = demos_dir() / task / "labels.toml"
    if not path.is_file():
        raise AssetError(f"task {task!r} has no label rule {path}; tasks: {sorted(TASKS)}")
    rule = tomllib.loads(path.read_text())
    needed = {"speed_bands": ("thresholds", "effects"), "aligned_and_fast": ("max_blade_angle", "min_speed", "effects")}
    kind = rule.get("rule")
    if kind not in needed:
        raise AssetError(f"{path}: field 'rule' = {kind!r}; valid: {sorted(needed)}")
    missing = [k for k in needed[kind] if k not in rule]
    if missing:
        raise AssetError(f"{path}: rule '{kind}' needs fields {missing}")
    if kind == "speed_bands" and (
        len(rule["effects"]) != len(rule["thresholds"]) + 1 or list(rule["thresholds"]) != sorted(rule["thresholds"])
    ):
        raise AssetError(f"{path}: 'thresholds' must increase and 'effects' have one more entry than them")
    return rule


def observed_effect(rule: dict, strike_speed: float, blade_angle: float = 0.0) -> str:
    """The label a person would give a strike, by the task's rule (see the module docstring).

    strike_speed : speed of the strike point at contact (m/s).
    blade_angle : angle between the blade plane and the cut plane (rad), for ``aligned_and_fast``.
    """
    if rule["rule"] == "speed_bands":
        return rule["effects"][int(np.searchsorted(rule["thresholds"], strike_speed, side="right"))]
    uncut, cut = rule["effects"]
    return cut if blade_angle < rule["max_blade_angle"] and strike_speed >= rule["min_speed"] else uncut


def surface_top(vertices: np.ndarray, faces: np.ndarray, x: float, y: float) -> float:
    """Highest z (m) where the vertical line through ``(x, y)`` meets a triangle surface.

    Each triangle whose xy-projection contains the point contributes the barycentric
    interpolation of its vertices' z.
    """
    p = vertices[faces]
    a, b, c = p[:, 0, :2], p[:, 1, :2], p[:, 2, :2]
    q = np.array([x, y])
    det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    ok = np.abs(det) > 1e-18
    with np.errstate(divide="ignore", invalid="ignore"):
        l1 = ((q[0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (q[1] - a[:, 1])) / det
        l2 = ((b[:, 0] - a[:, 0]) * (q[1] - a[:, 1]) - (q[0] - a[:, 0]) * (b[:, 1] - a[:, 1])) / det
        l0 = 1.0 - l1 - l2
        inside = ok & (l0 >= -1e-12) & (l1 >= -1e-12) & (l2 >= -1e-12)
    if not inside.any():
        raise AssetError(f"surface_top: the vertical line through ({x}, {y}) m misses the surface")
    z = l0[inside] * p[inside, 0, 2] + l1[inside] * p[inside, 1, 2] + l2[inside] * p[inside, 2, 2]
    return float(z.max())


def _axis_rotation(axis: np.ndarray, angle) -> np.ndarray:
    """Rotation matrices (…, 3, 3) about a unit ``axis`` by ``angle`` (rad), Rodrigues' formula."""
    return Rotation.from_rotvec(np.outer(np.atleast_1d(angle), axis)).as_matrix()


def _strike_frame(tool, strike) -> tuple[np.ndarray, np.ndarray]:
    """Tool-frame basis (a, b, n): long axis ⟂ strike normal, b = n × a, strike normal n."""
    n = np.asarray(strike.normal, dtype=float)
    a = np.array([1.0, 0.0, 0.0]) - n[0] * n
    a /= np.linalg.norm(a)
    return np.column_stack([a, np.cross(n, a), n]), np.asarray(strike.center, dtype=float)


def _swing_angle_profile(t, t_start, t_swing, swing_angle, end_angle, omega):
    """φ(t): hold Φ, half minimum-jerk Φ → 0 (ends at speed ω), half minimum-jerk 0 → φ_end, hold."""
    t_contact = t_start + t_swing
    t_follow = 15.0 * abs(end_angle) / (8.0 * omega)
    approach = swing_angle * (1.0 - 2.0 * minimum_jerk(0.5 * (t - t_start) / t_swing))
    follow = abs(end_angle) * (1.0 - 2.0 * minimum_jerk(0.5 + 0.5 * (t - t_contact) / t_follow))
    return np.where(t < t_contact, approach, follow)


def generate_demo(task: str, index: int, seed: int, *, tool=None, target=None, rule=None) -> Demonstration:
    """Demonstration number ``index`` of a task's seeded set (see the module docstring).

    Its random stream is ``SeedSequence([seed, crc32(task), index])``, so it does not depend on
    how many others are generated. ``tool``, ``target`` and ``rule`` may be passed to avoid reloading them.
    """
    from toolphys.assets.targets import load_target
    from toolphys.assets.tools import load_tool

    if task not in TASKS:
        raise AssetError(f"no demonstration generator for task {task!r}; valid: {sorted(TASKS)}")
    spec = TASKS[task]
    tool = tool or load_tool(spec["tool"])
    target = target or load_target(spec["target"])
    rule = rule or load_label_rule(task)
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), zlib.crc32(task.encode()), int(index)]))

    speed = float(rng.uniform(*spec["speed"]))
    radius = float(rng.uniform(*spec["radius"]))
    swing_angle = float(rng.uniform(*spec["swing_angle"]))
    if task == "walnut":
        heading = float(rng.uniform(-spec["heading"], spec["heading"]))
        r, angle = spec["offset"] * np.sqrt(rng.uniform()), rng.uniform(0.0, 2.0 * np.pi)
        cx, cy = r * np.cos(angle), r * np.sin(angle)
        tilt = rng.uniform(-spec["tilt"], spec["tilt"], size=2)
    else:
        heading = np.pi / 2.0 + float(rng.uniform(-spec["heading"], spec["heading"]))
        roll = float(rng.uniform(0.0, spec["roll"])) * rng.choice([-1.0, 1.0])
        cx = float(rng.uniform(*spec["cut_range"]))
        cy = float(rng.uniform(-spec["offset"], spec["offset"]))
        tilt = np.array([0.0, roll])
    contact = np.array([cx, cy, surface_top(target.vertices, target.surface, cx, cy)])

    t_swing = 15.0 * swing_angle * radius / (8.0 * speed)
    if not SWING_TIME[0] <= t_swing <= SWING_TIME[1]:
        t_swing = float(np.clip(t_swing, *SWING_TIME))
        swing_angle = 8.0 * speed * t_swing / (15.0 * radius)
    dt = 1.0 / TRACKER_RATE
    n_contact = int(np.ceil((rng.uniform(*HOLD_BEFORE) + t_swing) / dt))
    t_contact = n_contact * dt
    duration = max(float(rng.uniform(*DURATION)), t_contact + AFTER_CONTACT)
    t = np.arange(int(np.floor(duration / dt)) + 1) * dt

    u = np.array([np.cos(heading), np.sin(heading), 0.0])
    z = np.array([0.0, 0.0, 1.0])
    w = np.cross(u, z)
    pivot = contact - radius * u
    end_angle = -float(np.arcsin(min(contact[2] / radius, 1.0)))
    omega = speed / radius
    phi = _swing_angle_profile(t, t_contact - t_swing, t_swing, swing_angle, end_angle, omega)

    basis, strike_point = _strike_frame(tool, tool.part(tool.human_strike))
    R0 = np.column_stack([u, np.cross(-z, u), -z]) @ basis.T
    R_tilt = _axis_rotation(w, tilt[0])[0] @ _axis_rotation(u, tilt[1])[0]
    R_tool = _axis_rotation(w, phi) @ (R_tilt @ R0)
    strike = pivot + radius * (np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * z)
    position = strike - R_tool @ strike_point
    quaternion = Rotation.from_matrix(R_tool).as_quat(scalar_first=True)
    flips = np.concatenate([[False], np.einsum("ij,ij->i", quaternion[1:], quaternion[:-1]) < 0.0])
    quaternion[np.logical_xor.accumulate(flips)] *= -1.0

    normal_at_contact = R_tool[n_contact] @ np.asarray(tool.part(tool.human_strike).normal, dtype=float)
    d_tool = float(np.arccos(np.clip(-normal_at_contact[2], -1.0, 1.0)))
    meta = {
        "t_contact": float(t_contact),
        "strike_speed": speed,
        "contact_point": contact.tolist(),
        "strike_direction": [0.0, 0.0, -1.0],
        "strike_point_tool": strike_point.tolist(),
        "d_tool": d_tool,
        "swing_radius": radius,
        "swing_angle": float(swing_angle),
        "pivot": pivot.tolist(),
        "heading": float(heading),
        "tilt": [float(a) for a in tilt],
        "seed": int(seed),
        "index": int(index),
        "generator": "toolphys.assets.demo_generator",
    }
    blade_angle = 0.0
    if tool.blade:
        blade_normal = R_tool[n_contact] @ np.asarray(tool.blade_normal, dtype=float)
        blade_angle = float(np.arccos(np.clip(abs(blade_normal[0]) / np.linalg.norm(blade_normal), 0.0, 1.0)))
        meta["blade_angle"] = blade_angle
        meta["roll"] = float(tilt[1])
    return Demonstration(
        name=f"{task}-{index:03d}",
        tool=tool.name,
        target=target.name,
        t=t,
        position=position,
        quaternion=quaternion,
        effect=observed_effect(rule, speed, blade_angle),
        affordance_part=tool.human_grasp,
        functional_part=tool.human_strike,
        meta=meta,
    )


def generate_demos(task: str, n: int, seed: int) -> list[Demonstration]:
    """``n`` seeded human-like demonstrations of a task (``walnut`` or ``carrot``), named ``<task>-NNN``."""
    from toolphys.assets.targets import load_target
    from toolphys.assets.tools import load_tool

    if task not in TASKS:
        raise AssetError(f"no demonstration generator for task {task!r}; valid: {sorted(TASKS)}")
    if n < 1:
        raise AssetError(f"generate_demos: n must be at least 1, got {n}")
    tool = load_tool(TASKS[task]["tool"])
    target = load_target(TASKS[task]["target"])
    rule = load_label_rule(task)
    return [generate_demo(task, i, seed, tool=tool, target=target, rule=rule) for i in range(n)]
