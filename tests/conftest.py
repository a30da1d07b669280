"""Shared fixtures. Tests run headless (Agg) and single-threaded where it matters."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
