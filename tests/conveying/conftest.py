"""Fixtures of the conveying tests."""

import pytest
from conveying_scenes import small_config


@pytest.fixture
def config():
    return small_config()
