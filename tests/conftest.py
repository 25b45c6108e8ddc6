"""Shared pytest fixtures (keep minimal), and the lanes of the suite.

Every test is put in its lane from the fixtures it uses, so that no test can miss its lane:
``e2e`` (needs the end-to-end rebuild: the ``e2e`` or ``site`` fixture), ``browser`` (needs
Chromium: the ``browser`` fixture), ``cluster`` (needs a real SLURM: the ``slurm_run`` fixture of
tests/test_slurm.py). ``make check`` runs everything else except the large-sample validations
marked ``slow`` (``-m "not e2e and not browser and not cluster and not slow"``); ``make test``
runs all of it.
"""

import mpmath
import pytest

LANES = {"e2e": {"e2e", "site"}, "browser": {"browser"}, "cluster": {"slurm_run"}}


def _xdist_group(item):
    """Tests that share an expensive fixture run in one pytest-xdist worker (``--dist
    loadgroup``), so that the fixture is made once: the session-scoped fixtures of this suite
    (the end-to-end rebuild) by name, module-scoped ones by module. Everything else is spread
    test by test."""
    info = getattr(item, "_fixtureinfo", None)
    if info is None:
        return None
    session, module = set(), False
    for name, defs in info.name2fixturedefs.items():
        d = defs[-1]
        if not d.baseid:                 # pytest's and plugins' own fixtures (tmp_path_factory, ...)
            continue
        if d.scope == "session":
            session.add(name)
        elif d.scope in ("module", "package"):
            module = True
    if session:
        return "session-" + min(session)
    if module:
        return "module-" + item.path.name
    return None


@pytest.hookimpl(tryfirst=True)                    # before xdist reads the groups
def pytest_collection_modifyitems(config, items):
    for item in items:
        used = set(getattr(item, "fixturenames", ()))
        for lane, fixtures in LANES.items():
            if used & fixtures:
                item.add_marker(getattr(pytest.mark, lane))
        group = _xdist_group(item)
        if group:
            item.add_marker(pytest.mark.xdist_group(group))


@pytest.fixture(autouse=True)
def _restore_mpmath_precision():
    """Each test starts and ends at the same global mpmath precision: a test that sets
    mpmath.mp.dps must not change the precision seen by later tests (order independence)."""
    prec = mpmath.mp.prec
    yield
    mpmath.mp.prec = prec


@pytest.fixture(scope="session")
def e2e(tmp_path_factory):
    """The whole workflow (d = 2, d = 3 and the site: targets `all site`) run from nothing in a
    copy of the repository (2 cores) under another machine's settings, then a dry run
    (tests/test_workflow.py::_e2e). Shared by test_workflow.py and test_site.py."""
    from test_workflow import _e2e, _other_machine_env
    return _e2e(tmp_path_factory, "e2e", _other_machine_env(), targets=("all", "site"))
