"""result.json: the answer of a solve as plain JSON, per ``docs/result.schema.json``
(format ``graspopt-result/1``). Points and vectors are in the hand frame;
planar points and vectors have 2 entries (x, y)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any, Optional

import numpy as np

from . import _core
from .output_files import write_atomic

FORMAT = "graspopt-result/1"


def _num(x: float) -> Optional[float]:
    x = float(x)
    return x if math.isfinite(x) else None


def _vec(v, dim: Optional[int] = None) -> list[float]:
    a = np.asarray(v, dtype=float).ravel()
    if dim is not None:
        a = a[:dim]
    return [float(x) for x in a]


def clean(v) -> np.ndarray:
    """The vector with round-off shown as 0: entries below 1e-9 of its largest
    (or of 1), e.g. 4 cos(π/2) = 2.4e-16. For display only; result.json keeps the values."""
    v = np.asarray(v, dtype=float).ravel()
    tol = 1e-9 * max(1.0, float(np.abs(v).max(initial=0.0)))
    return np.where(np.abs(v) < tol, 0.0, v) + 0.0  # + 0.0: no "-0"


def point_dim(scenario) -> int:
    return _core.point_dim(scenario.space)


def _kind(k) -> str:
    return "enveloping" if k == _core.ContactKind.ENVELOPING else "fingertip"


def contacts_json(scenario, finger_pose) -> list[dict]:
    d = point_dim(scenario)
    out = []
    for c in finger_pose.contacts:
        out.append({"link": int(c.link), "point": _vec(c.point, d), "normal": _vec(c.normal, d), "kind": _kind(c.kind)})
    return out


def ratio_objective(scenario) -> bool:
    """True when ρ is max_k |τ_k| / τ_max,k (no unit), not the paper's max_k |τ_k| (N·m)."""
    return scenario.objective == _core.Objective.MAX_TORQUE_RATIO


def joint_kinds(scenario) -> list:
    """Per finger, its joints' kinds in the order of its joint angles: "revolute" or "prismatic"."""
    return [list(f.joint_kinds) for f in scenario.hand.fingers]


def joint_unit(kind: str) -> str:
    """The unit of a joint's torque: N·m for a revolute joint, N (a force) for a prismatic one."""
    return "N" if kind == "prismatic" else "N·m"


def joint_units(scenario) -> list:
    """Per finger, per joint, the unit of its torque (joint_unit)."""
    return [[joint_unit(k) for k in kinds] for kinds in joint_kinds(scenario)]


def rho_unit(scenario) -> str:
    """The unit printed after a value of ρ or φ: the paper's max_k |τ_k| is in N·m for revolute joints, N for
    prismatic ones, and mixes the two for a hand of both (docs/decisions.md, "Prismatic and coupled joints")."""
    if ratio_objective(scenario):
        return "× τ_max"
    units = {u for per in joint_units(scenario) for u in per}
    return " or ".join(sorted(units)) if len(units) > 1 else units.pop()


def torque_ratios(scenario, torques) -> Optional[list[list[Optional[float]]]]:
    """|τ_k| / τ_max,k per finger (None for a joint without a limit); None when no joint has one. A joint another
    finger's joint drives (a coupling across fingers) has no actuator of its own: None; its leader's ratio is its
    actuator's, |τ_leader + multiplier τ_follower| / τ_max,leader (what the vertex LP bounds)."""
    limits = [np.asarray(f.effort_limits, dtype=float) for f in scenario.hand.fingers]
    if not any(np.isfinite(lim).any() for lim in limits):
        return None
    actuated = [np.array(ts, dtype=float) for ts in torques]
    for c, torque in zip(couplings(scenario), actuator_torques(scenario, torques)):
        actuated[c["leader_finger"]][c["leader_joint"]] = torque
        actuated[c["follower_finger"]][c["follower_joint"]] = math.nan
    return [[_num(abs(t) / m) if math.isfinite(m) and math.isfinite(t) else None for t, m in zip(ts, lim)]
            for ts, lim in zip(actuated, limits)]


def couplings(scenario) -> list[dict]:
    """The hand's joints that another finger's joint drives (a URDF <mimic> across fingers, HandModel.couplings:
    q_follower = multiplier q_leader + offset); [] for a hand without any."""
    return list(scenario.hand.urdf.couplings) if scenario.hand.urdf is not None else []


def actuator_torques(scenario, torques) -> list[float]:
    """Per coupling across fingers, its one actuator's torque τ_leader + multiplier τ_follower (virtual work: what
    the vertex LP bounds in place of the two joints' own), from the joint torques per finger."""
    return [float(torques[c["leader_finger"]][c["leader_joint"]] +
                  c["multiplier"] * torques[c["follower_finger"]][c["follower_joint"]]) for c in couplings(scenario)]


def couplings_json(scenario) -> list[dict]:
    """result.json's `optimum.couplings`: each coupling across fingers by finger index and joint name."""
    names = joint_names(scenario)
    joint = lambda finger, k: {"finger": int(finger), "joint": names[finger][k]}  # noqa: E731
    return [{"follower": joint(c["follower_finger"], c["follower_joint"]),
             "leader": joint(c["leader_finger"], c["leader_joint"]),
             "multiplier": _num(c["multiplier"]), "offset": _num(c["offset"])} for c in couplings(scenario)]


def split_per_finger(scenario, evaluation):
    """(torques per finger, forces per finger per contact) at the worst vertex, and the worst pose's contacts."""
    d = point_dim(scenario)
    pose = evaluation.worst[0]
    tau = np.asarray(evaluation.torques, dtype=float)
    force = np.asarray(evaluation.forces, dtype=float)
    torques, forces, contacts = [], [], []
    j = f = 0
    for finger, track in zip(scenario.hand.fingers, evaluation.fingers):
        n = finger.joints
        torques.append(tau[j:j + n])
        j += n
        fp = track.poses[pose] if 0 <= pose < len(track.poses) else track.reference
        per = []
        for _ in fp.contacts:
            per.append(force[f:f + d])
            f += d
        forces.append(per)
        contacts.append(fp.contacts)
    return torques, forces, contacts


def epsilon_quality(scenario, ev) -> Optional[float]:
    """The Ferrari–Canny ε (L1) of the grasp's contacts at B_r, torques about the
    object's reference point divided by its largest radius (GraspIt!'s choices,
    docs/decisions.md). For reference only: the search optimises ρ. None when
    the exact hull has too many primitive wrenches to enumerate, and for a spatial object."""
    if scenario.space == _core.Space.SPATIAL:
        # The 6-D exact hull enumerates C(K, 6) subsets of K = contacts x sides primitive wrenches: 1.2 s
        # for the embedded Case I's 3 contacts x 8, ~8 s for the Allegro's 4 x 8 (C(32, 6) = 906,192):
        # too slow for a reference figure (docs/decisions.md).
        return None
    contacts = [c for track in ev.fingers for c in track.reference.contacts]
    pose = np.asarray(scenario.reference_pose)
    reference = pose[:3, 3]
    radius = _core.max_radius(list(scenario.object.placed_vertices(pose)), reference)
    try:
        return _num(_core.epsilon_quality(scenario.space, contacts, reference, radius, scenario.cones.sides))
    except ValueError as e:
        if "too many for the exact hull" not in str(e):
            raise
        return None


def optimum_json(scenario, ev) -> dict:
    d = point_dim(scenario)
    fingertips, angles, contacts, envelops = [], [], [], []
    for i, track in enumerate(ev.fingers):
        ref = track.reference
        fingertips.append(_vec(scenario.object.candidates[ev.candidate.points[i]].point, d))
        angles.append(_vec(ref.q))
        contacts.append(contacts_json(scenario, ref))
        envelops.append([int(v) for v in ref.enveloping])
    return {
        "base": _vec(ev.candidate.base, d),
        "points": [int(p) for p in ev.candidate.points],
        "fingertips": fingertips,
        "joint_angles": angles,
        "joint_names": joint_names(scenario),
        "joint_kinds": joint_kinds(scenario),
        "configurations": [[_vec(track.poses[p].q) for track in ev.fingers] for p in range(len(scenario.poses))],
        "contacts": contacts,
        "enveloping": bool(ev.enveloping),
        "enveloped_vertices": envelops,
        "epsilon_quality": epsilon_quality(scenario, ev),
        **palm_json(scenario, ev.candidate),
        **({"couplings": couplings_json(scenario)} if couplings(scenario) else {}),
    }


def object_frame_json(loaded) -> Optional[dict]:
    """result.json's `object_frame`: where Σ_O (every output's frame) lies in the frame the file gives the object
    in, when they differ (a solid moved to its centre of mass); None when they coincide."""
    offset = np.asarray(getattr(loaded, "object_offset", np.zeros(3)), dtype=float)
    return None if not offset.any() else {"offset": _vec(offset), "rotation": [_vec(r) for r in np.eye(3)]}


def joint_names(scenario) -> list:
    """Per finger, its joints' names in the order of its joint angles: a URDF hand's own joint names; a hand of
    links has none, so "<finger name> joint <k>", k from 1 at the base (docs/decisions.md)."""
    if scenario.hand.urdf is not None:
        return [list(f.joint_names) for f in scenario.hand.fingers]
    return [[f"{f.name or f'finger {i + 1}'} joint {k + 1}" for k in range(f.joints)]
            for i, f in enumerate(scenario.hand.fingers)]


def palm_json(scenario, candidate) -> dict:
    """Spatial: {"palm": its position and rotation (rows)}; planar: nothing (the base is the whole placement).
    Wherever a spatial candidate is named: one base position can carry several palm orientations."""
    if scenario.space != _core.Space.SPATIAL:
        return {}
    return {"palm": {"position": _vec(candidate.base), "rotation": [_vec(row) for row in np.asarray(candidate.rotation)]}}


def bracket_json(scenario, inscribed, circumscribed) -> dict:
    """The bracket ρ_in ≥ ρ_exact ≥ ρ_out of two searches of one spatial scenario, with the inscribed and the
    circumscribed m-sided pyramid (SearchResult each); the inscribed optimum is the answer safe for the real cone.
    A side whose search did not finish (None) is null."""
    def rho(r):
        return _num(r.rho) if r is not None and r.status == "optimal" else None

    upper, lower = rho(inscribed), rho(circumscribed)
    width = None if upper is None or lower is None else upper - lower
    if width is not None and abs(width) <= 1e-12 * max(1.0, abs(upper)):
        # the two models agree (e.g. forces in a plane of an aligned pyramid): round-off is no width, and the
        # two sides are written equal, never inverted by an ulp
        width, lower = 0.0, upper
    out = {"sides": int(scenario.cones.sides), "inscribed": upper, "circumscribed": lower, "width": width,
           "circumscribed_optimum": optimum_json(scenario, circumscribed.optimum) if lower is not None else None}
    return out


def worst_json(scenario, ev) -> dict:
    pose, a, w = (int(x) for x in ev.worst)
    torques, forces, _ = split_per_finger(scenario, ev)
    out = {
        "pose": pose,
        "acceleration_vertex": a,
        "wrench_vertex": w,
        "torques": [_vec(t) for t in torques],
        "forces": [[_vec(f) for f in per] for per in forces],
        "acceleration": _vec(scenario.sets.accelerations[pose][a]),
        "wrench": _vec(scenario.sets.wrenches[pose][w].wrench),
    }
    ratios = torque_ratios(scenario, torques)
    if ratios is not None:  # only where limits are given: the paper's files stay as they were
        out["torque_ratios"] = ratios
    if couplings(scenario):  # one actuator per coupling across fingers: its torque, which ρ bounds
        out["actuator_torques"] = [_num(t) for t in actuator_torques(scenario, torques)]
    return out


def add_objective(out: dict, scenario) -> None:
    """What ρ measures, when it is not the paper's max_k |τ_k| (nothing then, so the paper's files keep their form)."""
    if ratio_objective(scenario):
        out["objective"] = {"kind": "max_torque_ratio",
                            "torque_limits": [_vec(f.effort_limits) for f in scenario.hand.fingers],
                            "description": "rho = max over poses x RAS x REFS vertices of max_k |tau_k| / tau_max,k (no unit)"}


def obstacles_json(scenario) -> list[dict]:
    """The scene's obstacles as the file gave them (docs/scenario-format.md, "Obstacles"), in order: a
    plane's point and normal, a box's size and pose, a mesh's file and pose (planar: 2-D vectors and
    [x, y, θ] poses; spatial: 3-vectors and 4x4 poses), each with its frame."""
    d = point_dim(scenario)
    out = []
    for o in scenario.obstacles:
        x = {"shape": o.shape, "frame": o.frame}
        if o.shape == "plane":
            x["point"], x["normal"] = _vec(o.point, d), _vec(o.normal, d)
        else:
            pose = np.asarray(o.pose, dtype=float)
            if o.shape == "box":
                x["size"] = _vec(o.size, d)
            else:
                x["file"] = o.file
            x["pose"] = ([float(pose[0, 3]), float(pose[1, 3]), float(math.atan2(pose[1, 0], pose[0, 0]))] if d == 2
                         else [[float(v) for v in row] for row in pose])
        out.append(x)
    return out


def add_obstacles(out: dict, scenario) -> None:
    if len(scenario.obstacles):
        out["obstacles"] = obstacles_json(scenario)


def values_summary(scenario, ev) -> dict:
    """The largest φ per pose (over its RAS × REFS vertices), from Evaluation.values_by_pose."""
    out = []
    for chunk in ev.values_by_pose(scenario):  # a 3-D array or a list of 2-D ones: either way one 2-D per pose
        out.append(_num(np.nanmax(chunk)) if chunk.size and not np.all(np.isnan(chunk)) else None)
    return {"max_per_pose": out}


def reference_json(scenario) -> tuple[Optional[dict], Any]:
    if scenario.reference is None:
        return None, None
    ev = _core.evaluate(scenario, scenario.reference)
    rho = None if ev.rho is None else _num(ev.rho)
    out = {"rho": rho, "feasible": bool(ev.feasible) and rho is not None,
           "base": _vec(ev.candidate.base, point_dim(scenario)), "points": [int(p) for p in ev.candidate.points]}
    if not ev.feasible:
        out["reason"] = ev.reason or ev.rejection
    elif rho is None:
        out["reason"] = "a required vertex has no solution (the vertex LP is infeasible)"
    return out, ev


def stats_json(stats: dict) -> dict:
    out = dict(stats)
    out["rejected"] = {str(k): int(v) for k, v in stats.get("rejected", {}).items()}
    out["threads"] = max(1, int(out.get("threads", 1)))
    out["seconds"] = max(0.0, float(out.get("seconds", 0.0)))
    return out


def result_dict(scenario, result, *, source: Optional[str] = None, reference: Any = "compute",
                options: Optional[dict] = None, reason: Optional[str] = None) -> dict:
    """result.json for a SearchResult. ``reference``: a precomputed reference_json() pair, or "compute".
    A search stopped early (the time limit, the progress callback, Ctrl-C) is status "stopped" with the best
    grasp found so far (or none) and ``lower_bound``; ``reason`` overrides the result's own."""
    ref_json, _ = reference_json(scenario) if reference == "compute" else reference
    optimal = result.status == "optimal"
    stopped = result.status in ("stopped", "interrupted")
    best = optimal or (stopped and result.optimum_index >= 0)
    out: dict[str, Any] = {
        "format": FORMAT,
        "scenario": source if source is not None else scenario.name,
        "name": scenario.name,
        "status": "stopped" if stopped else result.status,
    }
    if not optimal:
        out["reason"] = reason or result.reason or "no candidate is feasible"
    out["rho"] = result.rho if best else None
    if stopped:
        out["lower_bound"] = None if result.lower_bound is None else _num(result.lower_bound)
    add_objective(out, scenario)
    if best:
        ev = result.optimum
        out["optimum_index"] = int(result.optimum_index)
        out["optimum"] = optimum_json(scenario, ev)
        out["worst"] = worst_json(scenario, ev)
        out["values"] = values_summary(scenario, ev)
        if optimal and len(result.top) > 1:  # the k best, proved (solve with top=k)
            out["top"] = [{"rank": k + 1, "index": int(i), "rho": float(e.rho),
                           "base": _vec(e.candidate.base, point_dim(scenario)),
                           "points": [int(p) for p in e.candidate.points], "worst": worst_json(scenario, e),
                           **palm_json(scenario, e.candidate)}
                          for k, (i, e) in enumerate(zip(result.top_index, result.top))]
    else:
        out["optimum"] = None
        out["worst"] = None
    out["reference"] = ref_json
    add_obstacles(out, scenario)
    out["stats"] = stats_json(result.stats)
    if options:
        out["options"] = options
    return out


def evaluation_dict(scenario, ev, *, source: Optional[str] = None, seconds: float = 0.0) -> dict:
    """result.json for one evaluated candidate (``graspopt evaluate``): a search space of that one candidate."""
    ref_json, _ = reference_json(scenario)
    out: dict[str, Any] = {"format": FORMAT, "scenario": source or scenario.name, "name": scenario.name,
                           "command": "evaluate", "status": "optimal" if ev.feasible else "infeasible"}
    add_objective(out, scenario)
    if ev.feasible:
        out["rho"] = ev.rho
        out["optimum"] = optimum_json(scenario, ev)
        out["worst"] = worst_json(scenario, ev)
        out["values"] = values_summary(scenario, ev)
    else:
        out["reason"] = ev.reason or ev.rejection
        out["rho"] = None
        out["optimum"] = None
        out["worst"] = None
        out["candidate"] = {"base": _vec(ev.candidate.base, point_dim(scenario)), "points": [int(p) for p in ev.candidate.points],
                            **palm_json(scenario, ev.candidate)}
    out["reference"] = ref_json
    add_obstacles(out, scenario)
    step1 = ev.rejection == "none"  # infeasible after step 1: a vertex LP has no solution
    rejected = {} if step1 else {ev.rejection: 1}
    out["stats"] = {"candidates": 1, "feasible": int(step1), "enveloping": int(step1 and ev.enveloping),
                    "rejected": rejected, "lp_solves": int(ev.lp_solves), "eliminated": 0,
                    "lp_infeasible": int(step1 and not ev.feasible),
                    "seconds": max(0.0, float(seconds)), "threads": 1, "method": "exhaustive"}
    return out


def write_json_atomic(path, data: dict) -> Path:
    """Write JSON to path through a temporary file in the same folder and os.replace: never half-written."""
    def write(f):
        json.dump(data, f, indent=2, allow_nan=False)
        f.write("\n")
    return write_atomic(path, write)


def write_values_csv(path, scenario, result) -> Path:
    """Every feasible candidate of a solve made with keep_values=True, one row each in index order:
    its index, base, points, and ``value`` with its ``kind``: exact (ρ_C), lower_bound (ρ_C ≥ value, what
    ruled it out), infeasible (a vertex LP has no solution) or unknown (the search stopped first).
    Spatial rows give the palm's rotation after its base, row by row (rotation_xx, rotation_xy, ..., rotation_zz)."""
    values = result.values
    if values is None:
        raise ValueError("result has no values: solve with keep_values=True")
    d = point_dim(scenario)
    fingers = len(scenario.hand.fingers)
    spatial = scenario.space == _core.Space.SPATIAL
    # spatial: the base is only the palm's position, its rotation tells apart grasps on one base
    rotation = [f"rotation_{r}{c}" for r in "xyz" for c in "xyz"] if spatial else []
    header = ["index"] + ["base_" + "xyz"[k] for k in range(d)] + rotation + [f"point_{i + 1}" for i in range(fingers)]
    header += ["value", "kind"]

    def write(f):
        out = csv.writer(f, lineterminator="\n")
        out.writerow(header)
        for index, value, kind in zip(values["index"], values["value"], values["kind"]):
            c = scenario.candidate_at(int(index))
            palm = np.asarray(c.base)[:d].tolist() + (np.asarray(c.rotation).ravel().tolist() if spatial else [])
            out.writerow([int(index)] + [repr(float(x)) for x in palm] + [int(p) for p in c.points]
                         + ["" if math.isnan(value) else repr(float(value)), kind])
    return write_atomic(path, write)


def refined_json(scenario, refined) -> dict:
    """result.json's ``refined`` block (docs/result.schema.json) from a RefineResult: the refined grasp, or
    the grid optimum with ``reason`` when refinement found nothing better or could not verify it."""
    d = point_dim(scenario)
    out: dict[str, Any] = {
        "rho": _num(refined.rho),
        "grid_rho": _num(refined.grid_rho),
        "improvement": _num(refined.improvement),
        "refined": bool(refined.refined),
        "base": _vec(refined.grasp.base, d),
        **palm_json(scenario, refined.grasp),
        "fingertips": [_vec(c.point, d) for c in refined.grasp.contacts],
        "sides": [int(k) for k in refined.grasp.sides],
        "fixed": list(refined.fixed),
        "evaluations": int(refined.evaluations),
        "infeasible_evaluations": int(refined.infeasible_evaluations),
        "verified": bool(refined.verified),
        "algorithm": refined.algorithm,
        "stop_reason": refined.stop_reason,
        "seconds": max(0.0, float(refined.seconds)),
    }
    if not refined.refined:
        out["reason"] = refined.reason
    return out
