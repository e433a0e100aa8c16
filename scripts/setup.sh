#!/usr/bin/env bash
# Create .venv (if needed) and install praxis with its dev tools. Idempotent; safe to run again.
#   PRAXIS_VENV         where the virtual environment lives (default: .venv in the repository)
#   PRAXIS_TORCH_INDEX  pip index for the CPU build of torch, for machines without a local CPU wheel,
#                       e.g. PyTorch's CPU wheel index (see pytorch.org, "Get started", CPU)
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${PRAXIS_VENV:-.venv}"
python="${PYTHON:-python3}"

if [ ! -x "$venv/bin/python" ]; then
  "$python" -m venv "$venv"
fi
# shellcheck disable=SC1091
. "$venv/bin/activate"
pip_q() { python -m pip install --disable-pip-version-check -q "$@" 2>&1 | grep -v '^WARNING: Location' || true; }

# torch first, the CPU build, so the project's torch range is already met and pip pulls no CUDA build.
if ! python -c "import torch" >/dev/null 2>&1; then
  if [ -n "${PRAXIS_TORCH_INDEX:-}" ]; then
    pip_q "torch==2.13.0" --index-url "$PRAXIS_TORCH_INDEX"
  else
    pip_q "torch==2.13.0"
  fi
fi
pip_q -e ".[dev]"
python -c "import praxis_cli, torch; assert '+cu' not in torch.__version__, torch.__version__" \
  || { echo "setup: praxis or the CPU build of torch did not install" >&2; exit 1; }

# Headless MuJoCo rendering uses EGL (Mesa llvmpipe on CPU machines).
if ! ldconfig -p 2>/dev/null | grep -q 'libEGL_mesa'; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    apt-get update -qq && apt-get install -y -qq libegl1 libegl-mesa0 libgl1-mesa-dri >/dev/null
  else
    echo "setup: install Mesa EGL (Debian: libegl1 libegl-mesa0 libgl1-mesa-dri) for headless rendering" >&2
  fi
fi
