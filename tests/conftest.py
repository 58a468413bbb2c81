import os
from pathlib import Path

import pytest

REFERENCE = Path(__file__).resolve().parent / "data" / "contact"


@pytest.fixture(scope="session")
def reference_dir():
    """CONTACT reference results shipped with the tests (see tests/data/contact/README.md)."""
    return REFERENCE


os.environ.setdefault("MPLBACKEND", "Agg")
