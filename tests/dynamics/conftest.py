import pytest


@pytest.fixture(autouse=True, scope="session")
def _map_cache(tmp_path_factory):
    """Adhesion maps of the tests go to a fresh cache (never the user's)."""
    import os

    d = tmp_path_factory.mktemp("maps")
    old = os.environ.get("WHEELRAIL_CACHE")
    os.environ["WHEELRAIL_CACHE"] = str(d)
    yield d
    if old is None:
        os.environ.pop("WHEELRAIL_CACHE", None)
    else:
        os.environ["WHEELRAIL_CACHE"] = old
