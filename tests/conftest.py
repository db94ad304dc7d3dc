"""Shared test setup: an identification cache private to the test session."""

import os
import tempfile

# Identified models are cached by content; the tests share one fresh cache per session, never the user's.
os.environ.setdefault("SLOSHTRAY_CACHE_DIR", tempfile.mkdtemp(prefix="sloshtray-test-cache-"))
