#!/usr/bin/env bash
# Create .venv in the repository and install chasebench with its test tools.
# torch goes first as a CPU build: a bare `torch` requirement on a machine without it would pull
# a multi-GB CUDA build. CHASEBENCH_TORCH overrides the pin (e.g. "torch" on a GPU machine).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
. .venv/bin/activate
python -m pip install --quiet --upgrade pip
python -m pip install --quiet "${CHASEBENCH_TORCH:-torch==2.13.0}"
python -m pip install --quiet -e ".[dev]"
echo "chasebench installed in $(pwd)/.venv"
