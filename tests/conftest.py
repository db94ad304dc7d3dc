"""Shared test setup: an identification cache private to the test run, shared by its xdist workers."""

import os
import tempfile
import uuid
from pathlib import Path

# Identified models are cached by content; a test run uses one fresh cache, never the user's.
_run_id = os.environ.get("PYTEST_XDIST_TESTRUNUID") or uuid.uuid4().hex
_cache = Path(tempfile.gettempdir()) / f"sloshtray-test-cache-{_run_id}"
_cache.mkdir(parents=True, exist_ok=True)
os.environ.setdefault("SLOSHTRAY_CACHE_DIR", str(_cache))

# Two xdist workers on two cores: one BLAS thread each. Threaded BLAS on the planner's tiny matrices
# under a loaded machine costs 100x (expm of a 4x4: 22 ms instead of 0.07 ms).
from threadpoolctl import threadpool_limits  # noqa: E402

threadpool_limits(limits=1)
