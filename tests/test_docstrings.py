"""Every public member of the result and scenario types a Python user reads has a docstring (issue 26: 43 of
59 had none), so that help() and an editor say what each one is."""

import pytest

import graspopt._core as core

CLASSES = ["SearchResult", "Evaluation", "Scenario", "BracketResult", "Candidate", "FingerPose", "Contact",
           "FingerTrack", "Finger", "Object"]


@pytest.mark.parametrize("name", CLASSES)
def test_every_public_member_has_a_docstring(name):
    cls = getattr(core, name)
    assert (cls.__doc__ or "").strip(), name
    missing = [m for m, v in vars(cls).items()
               if not m.startswith("_") and not (getattr(v, "__doc__", None) or "").strip()]
    assert missing == [], f"{name}: {missing}"
