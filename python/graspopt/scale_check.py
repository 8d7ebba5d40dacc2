"""Unit slips that load without error (issue 26): a 40 m box meant in mm, bases in mm, a 150 kg object for a
hand of 0.1 kg, a 35 rad joint limit (of a revolute joint; a prismatic one's limits are lengths), μ = 30. Each is a valid scenario, so none is refused; the command line
warns with the figure that looks wrong (docs/decisions.md, "Unit slips").

The thresholds are generous: the paper's examples, the spatial examples and every test scenario pass silent."""

from __future__ import annotations

import math

import numpy as np

from . import _core

__all__ = ["scale_warnings"]

TWO_PI = 2.0 * math.pi


def _finger_reach(finger) -> float:
    """How far the fingertip can be from the finger's first joint: its links' lengths end to end, each
    prismatic joint drawn out to its largest travel (Finger.reach)."""
    return float(finger.reach)


def _object_points(scenario) -> np.ndarray:
    if scenario.space == _core.Space.SPATIAL:
        return np.asarray(scenario.object.surface[0], dtype=float)
    return np.asarray(scenario.object.placed_vertices(np.eye(4)), dtype=float)


def _hand_mass(scenario):
    """The links' masses, for a hand of links (a URDF hand's are in its file's inertials: None here)."""
    if scenario.hand.urdf is not None:
        return None
    return sum(link.mass for f in scenario.hand.fingers for link in f.links)


def scale_warnings(scenario) -> list[str]:
    """What in `scenario` looks like a unit slip, each with its figure (an empty list: nothing)."""
    out = []
    fingers = list(scenario.hand.fingers)
    reach = max(_finger_reach(f) for f in fingers)
    mounts = np.array([np.asarray(f.mount)[:3, 3] for f in fingers])
    hand_span = reach + float(np.linalg.norm(mounts - mounts.mean(axis=0), axis=1).max())
    points = _object_points(scenario)
    size = float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))
    if size > 10.0 * hand_span:
        out.append(f"the object is {size:.3g} m across and the hand spans {hand_span:.3g} m: is a length in mm "
                   "(the format's lengths are in m)?")
    bases = np.asarray(scenario.search.bases, dtype=float)
    far = float(np.linalg.norm(bases, axis=1).max()) if len(bases) else 0.0
    if far > 10.0 * (hand_span + size):
        out.append(f"a base position is {far:.3g} m from the object, beyond 10 times the hand's span and the "
                   f"object's size ({hand_span + size:.3g} m): are the bases in mm?")
    moved = max(float(np.linalg.norm(np.asarray(p)[:3, 3])) for p in scenario.poses)
    if moved > 10.0 * (hand_span + size):
        out.append(f"a pose moves the object by {moved:.3g} m, beyond 10 times the hand's span and the object's "
                   f"size ({hand_span + size:.3g} m): are the poses in mm?")
    hand_mass = _hand_mass(scenario)
    if hand_mass and scenario.object.mass > 100.0 * hand_mass:
        out.append(f"the object's mass is {scenario.object.mass:.3g} kg, over 100 times the hand's links' "
                   f"({hand_mass:.3g} kg): is it in g, or is the hand's mass in kg too?")
    # torques only (N m): a prismatic joint's effort limit is a force (N), no lever arm to compare
    efforts = [e for f in fingers for e, kind in zip(np.asarray(f.effort_limits, dtype=float), f.joint_kinds)
               if math.isfinite(e) and kind == "revolute"]
    weight = scenario.object.mass * 9.81
    if efforts and weight * reach > 10.0 * sum(efforts):
        out.append(f"the object weighs {weight:.3g} N, and at the fingers' reach ({reach:.3g} m) that is over 10 "
                   f"times the joints' effort limits together ({sum(efforts):.3g} N m): is the mass in kg?")
    if scenario.object.friction > 2.0:
        out.append(f"friction μ = {scenario.object.friction:.3g}, above 2 (rubber on rubber is about 1): is it "
                   "meant?")
    for i, f in enumerate(fingers):
        for k, (lo, hi, kind) in enumerate(zip(np.asarray(f.lower_limits), np.asarray(f.upper_limits), f.joint_kinds)):
            if kind == "revolute" and max(abs(lo), abs(hi)) > TWO_PI + 1e-9:  # a prismatic joint's are in m
                out.append(f"finger {i + 1} ({f.name or 'unnamed'}) joint {k + 1}: limits [{lo:.3g}, {hi:.3g}] rad "
                           "go beyond ±2π: are they in degrees?")
    return out
