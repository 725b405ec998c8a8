import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def scenes():
    """The repository's scenes folder."""
    return ROOT / "scenes"
