import os
from pathlib import Path

import pytest

REFERENCE = Path(__file__).resolve().parent / "data" / "contact"


@pytest.fixture(scope="session")
def reference_dir():
    """CONTACT reference results shipped with the tests (see tests/data/contact/README.md)."""
    return REFERENCE


os.environ.setdefault("MPLBACKEND", "Agg")
# a test never compiles the kernels on first use (make install has built them; tests/test_aot.py tests the build)
os.environ.setdefault("WHEELRAIL_AOT_BUILD", "0")


@pytest.fixture(autouse=True, scope="session")
def _map_cache(tmp_path_factory):
    """Adhesion maps of the tests go to one fresh cache for the session (never the user's): a map one test built,
    another with the same key reads (the examples' subprocesses too)."""
    d = tmp_path_factory.mktemp("maps")
    old = os.environ.get("WHEELRAIL_CACHE")
    os.environ["WHEELRAIL_CACHE"] = str(d)
    yield d
    if old is None:
        os.environ.pop("WHEELRAIL_CACHE", None)
    else:
        os.environ["WHEELRAIL_CACHE"] = old
