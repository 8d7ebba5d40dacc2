"""URDF hands: per call, on every finger of the Allegro hand (example-robot-data),
forward kinematics + the tip's point Jacobian (graspopt, timed in C++ and from
Python) against Pinocchio's FK + frame Jacobian in the same run, and the
general inverse kinematics (SLSQP, graspopt's choice, and KDL's LMA with
clamping): mean and worst time per call and the success rate; and one FCL
finger-object check per call (every link of the finger against a box and
against a mesh object, timed in C++).

    python3 bench/bench_hands.py [--quick]
"""

from __future__ import annotations

import argparse
import importlib.metadata
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402

import graspopt  # noqa: E402

TIPS = ["link_3.0_tip", "link_7.0_tip", "link_11.0_tip", "link_15.0_tip"]


def allegro() -> str:
    dist = importlib.metadata.distribution("example-robot-data")
    for f in dist.files or []:
        if str(f).endswith("allegro_hand_description/urdf/allegro_right_hand.urdf"):
            return str(dist.locate_file(f))
    raise SystemExit("example-robot-data has no Allegro hand")


def random_q(f, rng):
    return rng.uniform(f.lower_limits, f.upper_limits)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer calls (smoke run)")
    args = ap.parse_args()
    calls, ik_calls = (2000, 100) if args.quick else (20000, 1000)
    path = allegro()
    fingers = graspopt.load_urdf_fingers(path, "palm_link", TIPS)
    hand = graspopt.load_hand(path, palm="palm_link", fingers=TIPS)
    # The object: a 6 cm cube in front of the palm where the fingers close,
    # as an FCL box and as a 12-triangle mesh.
    object_pose = np.eye(4)
    object_pose[:3, 3] = [0.08, 0.0, 0.1]
    corners = np.array([[x, y, z] for z in (-0.03, 0.03) for y in (-0.03, 0.03) for x in (-0.03, 0.03)])
    faces = np.array([[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
                      [2, 6, 7], [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5]])
    objects = {"box": graspopt.Shape.box([0.06, 0.06, 0.06]), "mesh": graspopt.Shape.mesh(corners, faces)}
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    rng = np.random.default_rng(1)

    print(f"Allegro hand ({path.split('site-packages/')[-1]}), {calls} FK+J calls, {ik_calls} IK calls per finger")
    print(f"{'finger':<14} {'graspopt C++':>13} {'graspopt py':>12} {'pinocchio py':>13} | "
          f"{'IK slsqp mean/worst':>20} {'ok':>6} | {'IK lma mean/worst':>18} {'ok':>6} | "
          f"{'FCL box':>9} {'FCL mesh':>9}")
    for i, f in enumerate(fingers):
        qs = [random_q(f, rng) for _ in range(calls)]
        cpp, _ = graspopt._core._time_fk_jacobian(f, qs)

        t0 = time.perf_counter()
        for q in qs:
            p = f.link_points(q)[-1]
            f.point_jacobian(q, f.segments - 1, p)
        py = (time.perf_counter() - t0) / calls

        tip = model.getFrameId(f.name)
        full = pin.neutral(model)
        idx = [model.joints[model.getJointId(n)].idx_q for n in f.joint_names]
        t0 = time.perf_counter()
        for q in qs:
            full[idx] = q
            pin.forwardKinematics(model, data, full)
            pin.updateFramePlacement(model, data, tip)
            pin.computeFrameJacobian(model, data, full, tip, pin.LOCAL_WORLD_ALIGNED)
        pin_py = (time.perf_counter() - t0) / calls

        targets = [f.link_points(random_q(f, rng))[-1] for _ in range(ik_calls)]
        cols = []
        for solver in (graspopt.IkSolver.SLSQP, graspopt.IkSolver.LMA):
            ik = graspopt.GeneralIk(f, graspopt.IkOptions(solver=solver))
            times, ok = [], 0
            for t in targets:
                t0 = time.perf_counter()
                r = ik.solve(np.eye(4), np.zeros(3), t)
                times.append(time.perf_counter() - t0)
                ok += bool(r) and np.linalg.norm(f.link_points(r.q)[-1] - t) <= 1e-10
            cols.append(f"{1e3 * np.mean(times):8.3f}/{1e3 * max(times):7.3f} ms {100 * ok / ik_calls:5.1f}%")
        fcl = [graspopt._core._time_finger_object(hand, i, qs, objects[k], object_pose)[0] for k in ("box", "mesh")]
        print(f"{f.name:<14} {1e6 * cpp:10.2f} us {1e6 * py:9.2f} us {1e6 * pin_py:10.2f} us | "
              f"{cols[0]:>28} | {cols[1]:>26} | {1e6 * fcl[0]:6.2f} us {1e6 * fcl[1]:6.2f} us")
    print("(graspopt C++: link_points + point_jacobian in a C++ loop; py: the same through the bindings, "
          "a FingerWorkspace made per call; pinocchio py: forwardKinematics + updateFramePlacement + "
          "computeFrameJacobian on the full 16-joint hand from Python; FCL: HandModel.finger_object, every "
          "link's URDF <collision> shapes against the object, in a C++ loop)")


if __name__ == "__main__":
    main()
