"""Shared fixtures; `tests/` is on sys.path so that the independent reference models import.

The fast loop: `python -m pytest -m "not slow"` (a few minutes); the whole suite without `-m`.

The creep-force tables (railcorr's cache, ``$RAILCORR_CACHE``) are built into a folder of this
test run unless the environment names one: the tests neither read nor fill the user's cache.
"""

import atexit
import functools
import inspect
import os
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))

if not os.environ.get("RAILCORR_CACHE"):
    # before railcorr is imported; the commands the tests start as processes inherit it
    os.environ["RAILCORR_CACHE"] = tempfile.mkdtemp(prefix="railcorr-test-cache-")
    atexit.register(shutil.rmtree, os.environ["RAILCORR_CACHE"], ignore_errors=True)


def stand_in_for(real):
    """Decorator of a test's stand-in for a real function or class of the package or the engine:
    every call of the stand-in is first bound to the real one's signature
    (``inspect.signature``), so a call the real API would refuse fails in the test too; a
    stand-in class must have every public attribute of the real class, and each method it
    defines is checked against the real method of that name (its constructor against the real
    constructor). A stand-in therefore cannot drift from the API it stands in for."""

    def checked(fn, sig, bind_self=False):
        @functools.wraps(fn)
        def call(*args, **kwargs):
            if bind_self:
                sig.bind(*args[1:], **kwargs)
            else:
                sig.bind(*args, **kwargs)
            return fn(*args, **kwargs)

        return call

    def decorate(fake):
        if not inspect.isclass(fake):
            return checked(fake, inspect.signature(real))
        missing = [n for n in dir(real) if not n.startswith("_") and not hasattr(fake, n)]
        assert not missing, f"stand-in {fake.__name__} lacks {missing} of {real.__name__}"
        for name, attr in list(vars(fake).items()):
            if name.startswith("_") or not hasattr(real, name):
                continue
            if isinstance(attr, staticmethod):
                sig = inspect.signature(getattr(real, name))
                setattr(fake, name, staticmethod(checked(attr.__func__, sig)))
            elif inspect.isfunction(attr):
                setattr(fake, name, checked(attr, inspect.signature(getattr(real, name))))
        fake.__init__ = checked(fake.__init__, inspect.signature(real), bind_self=True)
        return fake

    return decorate


@pytest.fixture(scope="session")
def jin2006():
    import railcorr

    return railcorr.load_scenario("jin2006")


SMALL_TABLE = (6e-3, 61, 10e-3, 5)
"""A coarse contact-geometry table (±6 mm, 61 shifts; ±10 mrad, 5 yaws): enough on the tangent
and the first metres of the transition, and built in about a second."""


def near_wear_zone(**changes):
    """The default scenario with a 0.5 m tangent and the wear zone at 2.55-3.75 m along the track
    (zone_start 2.05 m from the start of the transition), 0.1 ms output everywhere: a run of the
    bogie from 1.25 m puts the leading wheelset in the zone at once; the trailing wheelset
    (2.4 m behind) reaches it only when the bogie is at 3.75 m."""
    import railcorr

    base = {
        "curve": {"tangent_length": 0.5},
        "wear": {"zone_start": 2.05, "zone_length": 1.2},
        "numerics": {"output_interval": 1e-4, "output_interval_wear_zone": 1e-4},
    }
    for k, v in changes.items():
        base.setdefault(k, {}).update(v)
    return railcorr.load_scenario("jin2006").replace(**base)


@pytest.fixture(scope="session")
def leading_only_passage():
    """A 0.4 m passage that ends before the trailing wheelset reaches the wear zone (the leading
    one runs 0.3 m in it)."""
    import railcorr

    return railcorr.run(near_wear_zone(), start=1.25, end=1.65, table=SMALL_TABLE)


@pytest.fixture(scope="session")
def paper_case_passage():
    """The paper's case (preset jin2006, unchanged), the bogie from 98.9 to 99.3 m: the leading
    wheelset 0.3 m into the wear zone (100-103.2 m). Started inside the curve: the start
    transient is in it (this serves the comparison logic, not the values)."""
    import railcorr

    return railcorr.run("jin2006", start=98.9, end=99.3, table=(12e-3, 61, 20e-3, 5))


def wear_fields(nx: int, ny: int, nk: int, **given) -> dict:
    """A stand-in for the wear part of the engine's passage dict, built from the engine's own
    declaration (``railcorr._core.wear_outputs()``): every declared field, of its declared
    shape, zero unless `given` (a given name that the engine does not declare is an error)."""
    from railcorr import _core

    sizes = {"wheel": 4, "rail": 2, "patch": 2, "x": nx, "y": ny, "zone_x": nk}
    out = {}
    declared = {o["name"]: o for o in _core.wear_outputs()}
    unknown = set(given) - set(declared)
    assert not unknown, f"not declared by the engine: {sorted(unknown)}"
    for name, o in declared.items():
        shape = tuple(sizes[d] for d in o["dims"])
        v = given.get(name)
        out[name] = np.zeros(shape) if v is None else np.broadcast_to(v, shape).copy()
    return out
