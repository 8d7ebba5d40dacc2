"""Fixtures shared by the test files (the paper's two scenarios, built once) and the two tiers.

The default run (`bash scripts/test.sh`, CI) runs every test not marked `long`, each sweep and fuzzer with a
fixed, derandomized sample. The long tier (`bash scripts/test.sh --long`, or `python3 -m pytest --long`) runs
the tests marked `long` (the rest of each sweep) and the tests whose budget depends on the tier (marked
`budget`) with their full budgets; GRASPOPT_LONG=1 tells the budgets, here and in the C++ tests."""

import os
from pathlib import Path

import pytest

from graspopt import paper

LONG = os.environ.get("GRASPOPT_LONG") == "1"


def pytest_addoption(parser):
    parser.addoption("--long", action="store_true",
                     help="run the long tier: the tests marked long, and the budgeted ones at full budget")


def pytest_configure(config):
    global LONG
    if config.getoption("--long"):
        os.environ["GRASPOPT_LONG"] = "1"  # before the test modules read their budgets
        LONG = True


def pytest_collection_modifyitems(config, items):
    def in_tier(item):
        marks = {m.name for m in item.iter_markers()}
        return ("long" in marks or "budget" in marks) if LONG else "long" not in marks
    kept = [item for item in items if in_tier(item)]
    if len(kept) != len(items):
        config.hook.pytest_deselected(items=[item for item in items if not in_tier(item)])
        items[:] = kept


def tier_budget(sample: int, full: int) -> int:
    """A sweep's size: `sample` in the default run, `full` in the long tier."""
    return full if LONG else sample


def urdf_case1_text(urdf: str = "planar_two_finger_hand.urdf") -> str:
    """examples/paper-case1.toml with its hand replaced by tests/data's planar two-finger URDF hand, named `urdf`."""
    text = (Path(__file__).resolve().parents[1] / "examples/paper-case1.toml").read_text()
    start, end = text.index("[hand.base]"), text.index("# A 0.05 x 0.10")
    hand = (f'[hand]\nurdf = "{urdf}"\npalm = "palm"\n'
            '[[hand.fingers]]\ntip = "l_tip"\n[[hand.fingers]]\ntip = "r_tip"\n')
    return text[:start] + hand + "\n" + text[end:]


@pytest.fixture(scope="session")
def case1():
    return paper.case1()


@pytest.fixture(scope="session")
def case2():
    return paper.case2()
