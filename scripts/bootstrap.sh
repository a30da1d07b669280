#!/usr/bin/env bash
# Create .venv in the repository and install chasebench with its test tools (about 2.4 GB on disk).
#
# torch goes first, as a CPU build where one can be had: on Linux, PyPI's plain torch wheel is the
# CUDA build (several GB). In order:
#   1. a local wheel pip already knows of (pip's find-links), taken without asking any index;
#   2. PyTorch's CPU wheel index;
#   3. whatever `torch` pip resolves (on Linux: the CUDA build), with a warning.
# CHASEBENCH_TORCH overrides all of it, e.g. CHASEBENCH_TORCH=torch on a GPU machine.
# The last line says which torch was installed and from where.
set -euo pipefail
cd "$(dirname "$0")/.."
TORCH_VERSION=2.13.0
CPU_INDEX=https://download.pytorch.org/whl/cpu
python3 -m venv .venv
. .venv/bin/activate
python -m pip install --quiet --upgrade pip
if [ -n "${CHASEBENCH_TORCH:-}" ]; then
    python -m pip install --quiet "$CHASEBENCH_TORCH"
    source="CHASEBENCH_TORCH=$CHASEBENCH_TORCH"
elif python -m pip install --quiet --no-index --no-deps "torch==${TORCH_VERSION}+cpu" 2>/dev/null; then
    source="a local CPU wheel"  # its dependencies come with chasebench's below, from the usual index
elif python -m pip install --quiet --retries 1 --timeout 30 "torch==${TORCH_VERSION}+cpu" --index-url "$CPU_INDEX"; then
    source="PyTorch's CPU index"
else
    echo "bootstrap: no CPU build of torch ${TORCH_VERSION} found; installing the default torch (on Linux, CUDA)" >&2
    python -m pip install --quiet "torch==${TORCH_VERSION}"
    source="the default index"
fi
python -m pip install --quiet -e ".[dev]"
python - "$source" <<'EOF'
import sys

import torch

build = f"CUDA {torch.version.cuda}" if torch.version.cuda else "CPU only"
print(f"chasebench installed in .venv: torch {torch.__version__} ({build}) from {sys.argv[1]}")
EOF
