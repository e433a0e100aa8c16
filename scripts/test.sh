#!/usr/bin/env bash
# Install (if needed) and run the whole default test suite. Extra arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# shellcheck disable=SC1091
. "${PRAXIS_VENV:-.venv}/bin/activate"
export MUJOCO_GL="${MUJOCO_GL:-egl}"
python -m pytest "$@"
