"""Fixtures of the conveying tests."""

import pytest
from conveying_scenes import small_config

from attrition.io.settings import study_settings


@pytest.fixture
def config():
    return small_config()


@pytest.fixture
def settings(config):
    """The small scene's typed settings (:class:`attrition.io.settings.StudySettings`)."""
    return study_settings(config)
