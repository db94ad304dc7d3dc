"""One BLAS thread inside the project's calls: the command line's and the API's functions."""

from __future__ import annotations

import scipy.linalg  # noqa: F401  (its own OpenBLAS, which the limit must reach too)
from threadpoolctl import threadpool_info, threadpool_limits

import sloshtray as st
from sloshtray.threads import one_blas_thread, single_blas_thread


def _blas_threads() -> set[int]:
    return {pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"}


def test_the_limit_holds_inside_and_is_restored_after():
    with threadpool_limits(limits=2, user_api="blas"):  # as on this 2-core machine, whatever CI has
        assert _blas_threads() == {2}
        with one_blas_thread():
            assert _blas_threads() == {1}
        assert _blas_threads() == {2}
        seen = single_blas_thread(_blas_threads)()
        assert seen == {1} and _blas_threads() == {2}


def test_the_api_runs_with_one_blas_thread(monkeypatch):
    """st.plan's own planner sees one BLAS thread (the planner's step is read from inside it)."""
    from sloshtray.control import planner

    seen = []
    original = planner.plan_maneuver

    def watched(*args, **kwargs):
        seen.append(_blas_threads())
        return original(*args, **kwargs)

    monkeypatch.setattr(planner, "plan_maneuver", watched)
    with threadpool_limits(limits=2, user_api="blas"):
        st.plan(st.load_model("cylinder49"), duration=1.6)
    assert seen and all(threads == {1} for threads in seen)
