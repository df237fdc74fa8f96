"""Fixtures of the DEM tests."""

import pytest
from dem_helpers import make_pipe_state


@pytest.fixture
def pipe_state():
    return make_pipe_state()
