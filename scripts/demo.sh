#!/usr/bin/env bash
# The main job on a bundled sample: compile a demonstration into a verified skill, validate the skill
# offline, and run it in the MuJoCo simulator, printing the paper-style step table.
#   bash scripts/demo.sh [TASK]      TASK: hand_over (default), pour_water, pull_drawer, open_lid, manipulate_pipette
# Outputs go to out/ (PRAXIS_OUT): the skill, the compile report (JSON + HTML) and the run log (MCAP).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# shellcheck disable=SC1091
. "${PRAXIS_VENV:-.venv}/bin/activate"
export MUJOCO_GL="${MUJOCO_GL:-egl}"
task="${1:-hand_over}"
out="${PRAXIS_OUT:-out}"
mkdir -p "$out"

echo "== praxis compile sample_demos/$task.mcap" >&2
praxis compile "sample_demos/$task.mcap" --task "$task" --out "$out/$task.skill.json" --report-dir "$out/${task}_report"
echo "== praxis validate $out/$task.skill.json" >&2
praxis validate "$out/$task.skill.json"
echo "== praxis run $out/$task.skill.json --backend sim" >&2
praxis run "$out/$task.skill.json" --backend sim --task "$task" --log "$out/${task}_run.mcap" || {
  code=$?
  echo "praxis run exited $code (6 = a step failed; see the table above)" >&2
  exit "$code"
}
