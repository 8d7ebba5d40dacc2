"""graspopt.Scenario checks what it is given and names the field (C++
validate, through the bindings): ValueError, never a crash or a silent
rejection of every candidate."""

import numpy as np
import pytest

import graspopt
from graspopt import paper


def scenario_with(candidates=None, poses=None, sets=None, search=None):
    obj = paper.rectangle() if candidates is None else graspopt.rectangle_object(
        paper.WIDTH, paper.HEIGHT, paper.MASS, paper.FRICTION, candidates)
    poses = poses if poses is not None else [np.eye(4)]
    if sets is None:
        sets = graspopt.RequiredSets([[np.zeros(3)] for _ in poses], [paper.refs_vertices()[:3] for _ in poses])
    return graspopt.Scenario("checks", graspopt.Space.PLANAR, paper.hand(), obj, poses, sets,
                             search if search is not None else paper.search_space())


def test_a_valid_scenario_builds():
    assert scenario_with().candidate_count == 441 * 40 * 39


def test_candidate_point_off_the_object():
    off = [graspopt.CandidatePoint(np.array([-0.02, 0.0]), np.array([1.0, 0.0])),
           graspopt.CandidatePoint(np.array([0.025, 0.0]), np.array([-1.0, 0.0]))]
    with pytest.raises(ValueError, match=r"object\.candidates\[0\]\.point: must lie on a side"):
        scenario_with(candidates=off)


def test_candidate_normal_pointing_out():
    out = [graspopt.CandidatePoint(np.array([-0.025, 0.0]), np.array([-1.0, 0.0])),
           graspopt.CandidatePoint(np.array([0.025, 0.0]), np.array([-1.0, 0.0]))]
    with pytest.raises(ValueError, match=r"object\.candidates\[0\]\.normal: must point into the object"):
        scenario_with(candidates=out)


def test_empty_and_mismatched_sets():
    with pytest.raises(ValueError, match=r"poses: the workspace needs at least one pose"):
        scenario_with(poses=[], sets=graspopt.RequiredSets([], []))
    bad = graspopt.RequiredSets([[]], [paper.refs_vertices()])
    with pytest.raises(ValueError, match=r"sets\.accelerations\[0\]: empty vertex list"):
        scenario_with(sets=bad)
    wrong_dim = graspopt.RequiredSets([[np.zeros(2)]], [paper.refs_vertices()])
    with pytest.raises(ValueError, match=r"sets\.accelerations\[0\]\[0\]: expected 3 components"):
        scenario_with(sets=wrong_dim)
    nan = graspopt.RequiredSets([[np.array([np.nan, 0.0, 0.0])]], [paper.refs_vertices()])
    with pytest.raises(ValueError, match=r"sets\.accelerations\[0\]\[0\]: must contain only finite numbers"):
        scenario_with(sets=nan)


def test_empty_base_grid():
    with pytest.raises(ValueError, match=r"search\.bases: the base grid has no points"):
        scenario_with(search=graspopt.SearchSpace(np.zeros((0, 2))))


def test_bad_search_options():
    s = scenario_with()
    with pytest.raises(ValueError, match="epsilon"):
        graspopt.solve(s, epsilon=float("nan"))
    with pytest.raises(ValueError, match="subsample"):
        graspopt.solve(s, subsample=-1)
    with pytest.raises(ValueError, match=r"candidate\.points"):
        graspopt.evaluate(s, graspopt.Candidate(np.array([0.0, -0.08]), [3]))
    with pytest.raises(ValueError, match=r"candidate\.points\[1\]"):
        graspopt.evaluate(s, graspopt.Candidate(np.array([0.0, -0.08]), [3, 99]))


def test_core_check_in_a_file_names_its_field():
    """validate()'s FieldError carries its field: the reader reports it as the file's field, no message parsing."""
    import tomllib
    from pathlib import Path
    d = tomllib.loads((Path(__file__).resolve().parents[1] / "examples" / "paper-case1.toml").read_text())
    d["object"]["candidates"] = [{"point": [-0.025, 0.0], "normal": [-1.0, 0.0]}, {"point": [0.025, 0.0], "normal": [-1.0, 0.0]}]
    del d["reference"]
    with pytest.raises(graspopt.ScenarioError) as info:
        graspopt.build(d, source="c.toml")
    assert info.value.field == "object.candidates[0].normal"
    assert info.value.detail == "must point into the object"
    assert str(info.value) == "c.toml: object.candidates[0].normal: must point into the object"
