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
