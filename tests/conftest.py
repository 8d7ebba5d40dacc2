"""Fixtures shared by the test files: the paper's two scenarios, built once."""

import pytest

from graspopt import paper


@pytest.fixture(scope="session")
def case1():
    return paper.case1()


@pytest.fixture(scope="session")
def case2():
    return paper.case2()
