"""`solve`: plan one strategy (grasp, striking part, roll) for a goal; `Planner` keeps the built
problems of one robot so that many strategies and goals reuse them.

Flow of one solve:

1. build the `VKC` (an unknown part, or a striking part larger than the goal's
   ``max_part_area``, gives a strategy with status ``invalid: …``);
2. the paper's IK step: ``q_g`` and ``q̇_g`` (`toolphys.plan.ik.GoalIK`);
3. ``goal_mode="two_step"``: the OCP with ``q_N = q_g``, ``v_N = q̇_g``;
   ``goal_mode="in_ocp"``: the OCP with the goal as terminal constraints, warm-started from the
   two-step solution when there is one. That solution is feasible for the in-OCP problem, so the
   in-OCP strategy keeps it (``meta["fallback"]`` says why) when IPOPT does not end lower —
   the in-OCP mode therefore never costs more than the two-step one;
4. an independent check that every limit holds at every knot (tolerance ``1e-6`` relative).
"""

from __future__ import annotations

import math

import numpy as np

from toolphys.errors import PlanningError, ToolphysError
from toolphys.plan.chain import Chain, functional_values
from toolphys.plan.ik import GoalIK
from toolphys.plan.ocp import GOAL_MODES, OCP, OCPResult
from toolphys.plan.strategy import Strategy
from toolphys.plan.vkc import build_vkc

__all__ = ["Planner", "solve", "limit_violations"]


def limit_violations(robot, q, qdot, u, rtol: float = 1e-6) -> list[str]:
    """Which joint limits a trajectory breaks, as readable strings (empty when all hold)."""
    out = []
    checks = (
        ("position below q_min", np.asarray(q) < robot.q_min - rtol * (1 + np.abs(robot.q_min))),
        ("position above q_max", np.asarray(q) > robot.q_max + rtol * (1 + np.abs(robot.q_max))),
        ("speed above v_max", np.abs(qdot) > robot.v_max * (1 + rtol)),
        ("torque above tau_max", np.abs(u) > robot.tau_max * (1 + rtol)),
    )
    for label, mask in checks:
        if np.any(mask):
            knots, joints = np.nonzero(mask)
            out.append(f"{label} at knot {int(knots[0])} joint {int(joints[0])}")
    return out


class Planner:
    """Planning problems of one robot, built on first use and reused.

    Parameters
    ----------
    robot : `toolphys.assets.types.Robot`.
    knots : OCP intervals N.
    transcription : ``"inverse"`` (RNEA, default) or ``"forward"`` (ABA).
    ik_seeds : IK seeds tried per goal (the start pose and random ones).
    T_guess : duration of the initial-guess trajectory (s).
    ocp_options : passed to `toolphys.plan.ocp.OCP` (weights, time bounds, clearance, and
        ``compile=True`` for compiled C: about 5x faster solves after a one-off build of tens of
        seconds per (robot, knots, transcription, goal mode), cached on disk).
    """

    def __init__(self, robot, *, knots: int = 40, transcription: str = "inverse", ik_seeds: int = 6,
                 T_guess: float = 1.0, **ocp_options):
        self.robot = robot
        self.knots, self.transcription = int(knots), transcription
        self.ik_seeds, self.T_guess = int(ik_seeds), float(T_guess)
        self.ocp_options = ocp_options
        self.chain = Chain(robot)
        self.ik = GoalIK(self.chain, compile=bool(ocp_options.get("compile", False)))
        self._ocps: dict[str, OCP] = {}

    def ocp(self, goal_mode: str) -> OCP:
        """The OCP for ``goal_mode``, built once."""
        if goal_mode not in self._ocps:
            self._ocps[goal_mode] = OCP(self.chain, knots=self.knots, transcription=self.transcription,
                                        goal_mode=goal_mode, **self.ocp_options)
        return self._ocps[goal_mode]

    def strike(self, vkc, goal, q, qdot) -> dict:
        """What a strike at the final state ``(q, q̇)`` delivers: the chain's effective mass along
        the goal direction (kg, tool included), the functional point's speed along it (m/s) and
        the goal's quantity (its unit, `toolphys.goal.GoalSpec.delivered`)."""
        functional = functional_values(vkc)
        mass = self.ik.effective_mass(q, functional, vkc.payload_values(), goal.direction)
        speed = float(goal.direction @ (np.array(self.chain.functional_jacobian(q, functional)) @ qdot))
        return {"effective_mass": mass, "strike_speed": speed, "delivered": goal.delivered(mass, speed)}

    def _strategy(self, tool, names, roll, goal_mode, goal, status, result: OCPResult | None, vkc, meta):
        if result is None:
            trajectory = {"t": np.zeros(0), "q": np.zeros((0, self.chain.nv)), "qdot": np.zeros((0, self.chain.nv)),
                          "u": np.zeros((0, self.chain.nv))}
            cost = {"C_u": math.nan, "C_qdot": math.nan, "T": math.nan, "total": math.nan}
        else:
            trajectory = {"t": result.t, "q": result.q, "qdot": result.qdot, "u": result.u}
            cost = {"C_u": result.C_u, "C_qdot": result.C_qdot, "T": result.T, "total": result.total}
            meta = {**meta, "iterations": result.iterations, "solve_time": result.solve_time,
                    **self.strike(vkc, goal, result.q[-1], result.qdot[-1])}
        return Strategy(
            robot=self.robot.name, tool=tool.name, affordance=str(names[0]), functional=str(names[1]),
            grasp_roll=float(roll), goal_mode=goal_mode, trajectory=trajectory, cost=cost, status=status,
            goal=goal, vkc=vkc, meta={"transcription": self.transcription, "knots": self.knots, **meta},
        )

    def _checked(self, result: OCPResult) -> str:
        if not result.success:
            return result.status
        broken = limit_violations(self.robot, result.q, result.qdot, result.u)
        return "ok" if not broken else "infeasible: " + "; ".join(broken)

    def solve(self, tool, affordance, functional, goal, *, grasp_roll: float = 0.0, goal_mode: str = "two_step",
              seed: int = 0, warm_start: np.ndarray | None = None) -> Strategy:
        """Plan one strategy; never raises for an unreachable goal or bad part (see module docstring)."""
        if goal_mode not in GOAL_MODES:
            raise PlanningError(f"goal_mode {goal_mode!r} is not one of {GOAL_MODES}")
        names = (getattr(affordance, "name", affordance), getattr(functional, "name", functional))
        try:
            vkc = build_vkc(self.robot, tool, affordance, functional, grasp_roll)
        except ToolphysError as exc:
            return self._strategy(tool, names, grasp_roll, goal_mode, goal, f"invalid: {exc}", None, None, {})
        names = (vkc.affordance.name, vkc.functional.name)
        if goal.max_part_area is not None and vkc.functional.area > goal.max_part_area:
            return self._strategy(tool, names, grasp_roll, goal_mode, goal,
                                  f"invalid: the striking part's area {vkc.functional.area:.3g} m² is above the goal's "
                                  f"{goal.max_part_area:.3g} m²", None, vkc, {})
        payload, fvals, box = vkc.payload_values(), functional_values(vkc), vkc.box_values()
        ik = self.ik.solve(fvals, box, goal, n_seeds=self.ik_seeds, seed=seed, payload=payload)
        if not ik.success and (goal_mode == "two_step" or ik.message.startswith("unreachable")):
            return self._strategy(tool, names, grasp_roll, goal_mode, goal, ik.message, None, vkc, {})
        two_step = None
        if ik.success:
            ocp = self.ocp("two_step")
            x0 = warm_start if warm_start is not None and goal_mode == "two_step" else \
                ocp.initial_guess(self.robot.q0, ik.q, ik.qdot, self.T_guess, payload)
            two_step = ocp.solve(payload, fvals, box, goal, x0, q_goal=ik.q, v_goal=ik.qdot)
            status = self._checked(two_step)
            if goal_mode == "two_step":
                return self._strategy(tool, names, grasp_roll, goal_mode, goal, status, two_step, vkc,
                                      {"q_goal": ik.q.tolist(), "qdot_goal": ik.qdot.tolist()})
            if status != "ok":
                two_step = None
        ocp = self.ocp("in_ocp")
        if warm_start is not None:
            x0 = warm_start
        elif two_step is not None:
            x0 = two_step.x
        else:
            x0 = ocp.initial_guess(self.robot.q0, ik.q, np.clip(ik.qdot, -self.robot.v_max, self.robot.v_max),
                                   self.T_guess, payload)
        result = ocp.solve(payload, fvals, box, goal, x0)
        status = self._checked(result)
        meta = {}
        if two_step is not None and (status != "ok" or result.total > two_step.total):
            reason = status if status != "ok" else f"in-OCP optimum {result.total:.6g} above the two-step {two_step.total:.6g}"
            meta["fallback"] = f"kept the two-step solution: {reason}"
            result, status = two_step, "ok"
        return self._strategy(tool, names, grasp_roll, goal_mode, goal, status, result, vkc, meta)


def solve(robot, tool, affordance, functional, goal, *, grasp_roll: float = 0.0, goal_mode: str = "two_step",
          knots: int = 40, transcription: str = "inverse", seed: int = 0, planner: Planner | None = None,
          compile: bool = False, solver: str = "ipopt") -> Strategy:
    """Plan the strategy (affordance, functional, grasp_roll) of ``tool`` for ``goal`` on ``robot``.

    Parameters
    ----------
    robot, tool : `Robot`, `Tool`.  affordance, functional : parts (Part, name or index).
    goal : `toolphys.goal.GoalSpec` (world frame).
    grasp_roll : rad.  goal_mode : ``"two_step"`` (the paper's) or ``"in_ocp"``.
    knots, transcription : OCP size and ``"inverse"`` / ``"forward"`` dynamics.
    seed : seed of the IK's random restarts.
    planner : a `Planner` of ``robot`` to reuse (its knots, transcription, compile and solver win).
    compile : solve compiled C instead of interpreted CasADi (`toolphys.plan.compiled`); without
        it the one problem is built in MX, quick to build (``inline=False``, `toolphys.plan.ocp`):
        to plan many strategies, build a `Planner` once instead.
    solver : ``"ipopt"`` or ``"fatrop"`` (`toolphys.plan.ocp.SOLVERS`).

    Returns
    -------
    Strategy : with ``status == "ok"`` or the reason it is invalid.
    """
    planner = planner or Planner(robot, knots=knots, transcription=transcription, compile=compile, solver=solver,
                                 inline=False)
    return planner.solve(tool, affordance, functional, goal, grasp_roll=grasp_roll, goal_mode=goal_mode, seed=seed)
