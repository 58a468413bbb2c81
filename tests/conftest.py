import os
from pathlib import Path

import pytest

SHARED = Path(__file__).resolve().parents[1].parent / "shared"
REFERENCE = SHARED / "reference" / "contact"


@pytest.fixture(scope="session")
def reference_dir():
    if not REFERENCE.is_dir():
        pytest.skip(f"outside reference data not found at {REFERENCE}")
    return REFERENCE


os.environ.setdefault("MPLBACKEND", "Agg")
