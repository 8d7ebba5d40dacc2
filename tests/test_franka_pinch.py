"""The Franka Hand pinching a box on a table (examples/franka-pinch.toml): two prismatic fingers on one actuator
(panda_finger_joint2 <mimic>s panda_finger_joint1; docs/decisions.md, "Prismatic and coupled joints").

The hand derivation (Σ_O, z up; the jaws close along y; contacts at (0, ∓w/2, z_c) with inward normals ±y).
The fingers must give the box F = m (0, a_y, g + a_z) through its centre and no moment (the REFS vertex
w = m g e_z taken with each palm acceleration a_h: w + m a_h). With f_L = (t_Lx, N_L, t_Lz) and
f_R = (t_Rx, -N_R, t_Rz):
  y: N_L - N_R = m a_y;   z: t_Lz + t_Rz = m (g + a_z);   about x: (w/2)(t_Rz - t_Lz) - z_c (N_L - N_R) = 0;
  about z and along x: t_Lx = t_Rx = 0.
So t_Lz = A - B, t_Rz = A + B with A = m (g + a_z) / 2 and B = (z_c / w) m a_y, each within μN (the 8-sided
pyramid, inscribed or circumscribed, is exact along z: there z is an edge of the one and a face's tangent of the
other). The joints (τ = aᵀ f + g_r, a the axis in Σ_O: the left jaw's -y, the right's +y, the palm being upside
down; g_r = -m_f aᵀ (g̃ - a_h)): τ_L = -N_L - m_f a_y, τ_R = -N_R + m_f a_y.
- Coupled: one actuator, τ_L + τ_R = -(N_L + N_R) (the jaws' own weights cancel). At a_y > 0, N_L = N_R + m a_y
  and the least N_R is max(|A + B|, |A - B| - μ m a_y)/μ: (A + B)/μ while 2|B| < μ m a_y (|z_c| < wμ/2 = 2 cm),
  so N_L + N_R = 2 (A + B)/μ + m a_y; a_y < 0 mirrors it (the jaws swap) to the same. The worst vertex has
  a_z = +3 m/s²:
      ρ(z_c) = m (g + a_z)/μ + m |a_y| (1 + 2 z_c / (w μ)),   z_c signed:
  a contact line below the centre of mass holds the lateral acceleration with the jaw that presses harder. So
  without the table the lowest candidates win (z_c = -6 mm); the table (8 mm below the centre; the tip box reaches
  9.25 mm below its contact) keeps only z_c > 1.25 mm: the grid's 2 mm.
- Uncoupled (the <mimic> taken out of the URDF: each jaw its own actuator): max(|τ_L|, |τ_R|) at a_y > 0 is
  |τ_L| = N_R + (m + m_f) a_y, N_R = (A + B)/μ as above:  ρ(z_c) = (A + B)/μ + (m + m_f) |a_y|.
Off centre (the palm 2 mm to a side) the jaws need q differing by 4 mm: the coupled hand rejects it as
coupled_joints, naming both values; the uncoupled one does not.
"""

from __future__ import annotations

import importlib.metadata
import json
import pathlib
import tomllib

import numpy as np
import pytest

import graspopt
from graspopt import cli
from test_cli import validate

REPO = pathlib.Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "franka-pinch.toml"
M, MU, G, A_Y, A_Z, W = 0.3, 0.8, 9.81, 3.0, 3.0, 0.05
M_F = 0.015  # each jaw's mass (the URDF's)
TABLE_Z = 0.002  # the lowest candidate height whose tip box clears the table


LOWEST = -0.006  # the lowest candidate height


def rho_coupled(z_c: float) -> float:
    return M * (G + A_Z) / MU + M * A_Y * (1.0 + 2.0 * z_c / (W * MU))


def rho_uncoupled(z_c: float) -> float:
    a, b = M * (G + A_Z) / 2.0, z_c / W * M * A_Y
    return (a + b) / MU + (M + M_F) * A_Y


def description() -> dict:
    try:
        importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("example-robot-data is not installed (a test dependency: scripts/setup.sh --test)")
    return tomllib.loads(EXAMPLE.read_text())


def solved(d: dict):
    s = graspopt.build(d, source=str(EXAMPLE), base_dir=EXAMPLE.parent)
    return s, graspopt.solve(s, threads=1)


def heights(s, result) -> list:
    return [float(s.object.candidates[p].point[2]) for p in result.optimum.candidate.points]


def test_the_example_solves_to_the_hand_derived_rho_above_the_table():
    s, r = solved(description())
    assert r.status == "optimal"
    assert s.hand.urdf.couplings == [{"follower_finger": 1, "follower_joint": 0, "leader_finger": 0,
                                      "leader_joint": 0, "multiplier": 1.0, "offset": 0.0}]
    assert r.rho == pytest.approx(rho_coupled(TABLE_Z), rel=1e-9)
    assert heights(s, r) == pytest.approx([TABLE_Z, TABLE_Z], abs=1e-12)
    assert abs(r.optimum.candidate.base[1]) < 1e-12  # centred: off centre the mimic refuses it
    # Off centre at the three heights above the table (the four below touch it first): coupled_joints.
    assert r.stats["rejected"]["coupled_joints"] == 2 * 3
    assert r.stats["rejected"]["obstacle"] > 0
    q = [float(t.reference.q[0]) for t in r.optimum.fingers]
    assert q == pytest.approx([W / 2 + 0.00002] * 2, abs=1e-9)  # the tip faces 0.02 mm inside the joint's line


def test_without_the_table_the_optimum_is_the_lowest_grasp():
    d = description()
    del d["obstacles"]
    s, r = solved(d)
    assert r.rho == pytest.approx(rho_coupled(LOWEST), rel=1e-9)
    assert heights(s, r) == pytest.approx([LOWEST, LOWEST], abs=1e-12)
    assert rho_coupled(TABLE_Z) - r.rho == pytest.approx(2 * M * A_Y * (TABLE_Z - LOWEST) / (W * MU))  # 0.36 N
    assert r.stats["rejected"]["coupled_joints"] == 2 * 7


def test_the_same_hand_uncoupled_bounds_each_jaw_and_takes_off_centre_grasps(tmp_path):
    d = description()
    share = pathlib.Path(importlib.metadata.distribution("example-robot-data").locate_file(
        "cmeel.prefix/share/example-robot-data"))
    text = (share / "robots/panda_description/urdf/panda.urdf").read_text()
    assert text.count("<mimic") == 1
    text = text.replace('<mimic joint="panda_finger_joint1"/>', "")
    text = text.replace("package://example-robot-data/", str(share) + "/")  # the meshes where they are
    (tmp_path / "panda.urdf").write_text(text)
    d["hand"]["urdf"] = str(tmp_path / "panda.urdf")
    s, r = solved(d)
    assert s.hand.urdf.couplings == []
    assert r.rho == pytest.approx(rho_uncoupled(TABLE_Z), rel=1e-9)
    assert "coupled_joints" not in r.stats["rejected"] or r.stats["rejected"]["coupled_joints"] == 0
    # Off centre is as good: the two jaws at their own q.
    off = graspopt.Candidate(np.array([0.0, 0.002, 0.10565]), [4, 11], np.diag([1.0, -1.0, -1.0]))
    e = graspopt.evaluate(s, off)
    assert e.feasible and e.rho == pytest.approx(rho_uncoupled(TABLE_Z), rel=1e-9)
    assert [float(t.reference.q[0]) for t in e.fingers] == pytest.approx([0.02702, 0.02302], abs=1e-9)


def test_an_off_centre_grasp_is_rejected_naming_the_mimics_numbers():
    s = graspopt.build(description(), source=str(EXAMPLE), base_dir=EXAMPLE.parent)
    off = graspopt.Candidate(np.array([0.0, 0.002, 0.10565]), [4, 11], np.diag([1.0, -1.0, -1.0]))
    e = graspopt.evaluate(s, off)
    assert not e.feasible
    assert e.reason.startswith("step 1: coupled_joints: finger 2's joint 1 (panda_rightfinger) is at 0.02302 m, "
                               "but its <mimic> of finger 1's joint 1 (panda_leftfinger) puts it at 0.02702 m "
                               "(at the reference pose B_r)"), e.reason


def test_result_json_and_the_summary_say_the_one_actuator(tmp_path, capsys):
    description()
    out = tmp_path / "out"
    assert cli.main(["solve", str(EXAMPLE), "--out", str(out), "--no-figures", "--threads", "1"]) == 0
    said = capsys.readouterr().out
    data = json.loads((out / "result.json").read_text())
    validate(data)
    opt = data["optimum"]
    assert opt["couplings"] == [{"follower": {"finger": 1, "joint": "panda_finger_joint2"},
                                 "leader": {"finger": 0, "joint": "panda_finger_joint1"},
                                 "multiplier": 1.0, "offset": 0.0}]
    assert opt["joint_kinds"] == [["prismatic"], ["prismatic"]]
    worst = data["worst"]
    (tau_l,), (tau_r,) = worst["torques"]
    rho = rho_coupled(TABLE_Z)
    assert worst["actuator_torques"] == [pytest.approx(tau_l + tau_r, abs=1e-12)]
    assert worst["actuator_torques"][0] == pytest.approx(-rho, rel=1e-9)  # the jaws close: negative along q
    # Each jaw's own force at the worst vertex, by the derivation: its palm acceleration is in the vertex's wrench.
    a_y = worst["wrench"][1] / M
    a, b = M * (G + A_Z) / 2.0, TABLE_Z / W * M * a_y
    n_r = (a + b) / MU if a_y > 0 else (a - b) / MU - M * a_y
    n_l = n_r + M * a_y
    assert [tau_l, tau_r] == pytest.approx([-n_l - M_F * a_y, -n_r + M_F * a_y], abs=1e-7)
    assert "one actuator drives panda_finger_joint1 and panda_finger_joint2 (<mimic>, multiplier 1)" in said
    assert f"= {worst['actuator_torques'][0]:+.4f} N" in said


def test_the_readme_quotes_the_examples_figures():
    """The README's Franka figures are these: ρ as derived, and the candidate count the file makes (21 palm
    placements × 14 points × 13 for the second finger)."""
    readme = (REPO / "README.md").read_text()
    assert f"franka-pinch: ρ = {rho_coupled(TABLE_Z):.6f} N" in readme
    assert f"{21 * 14 * 13} candidates, 3 feasible" in readme
    assert f"({rho_coupled(LOWEST):.5f} N at z_c = −6 mm)" in readme
