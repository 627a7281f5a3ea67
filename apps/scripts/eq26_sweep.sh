#!/usr/bin/env bash
# The evidence for the reading of Eq. (26) (docs/eq26.md): runs scenarios/suites/eq26_sweep.yaml once per
# plant delay x reading x N0, with `emma eval --set`, and writes OUT/sweep.md, a row per run of the suite:
# Table IV's p_max (F3B-P3, FB-P3, their ratio, F3B-P1, FB-P1), IV-B's worst fixed-window error, and the
# grasping experiments' successes at 0.2 / 0.3 / 0.5 m/s.
#   apps/scripts/eq26_sweep.sh [OUT]      (default OUT: eq26_sweep; EMMA=path/to/emma, default build/bin/emma)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
emma="${EMMA:-build/bin/emma}"
out="${1:-eq26_sweep}"
suite=scenarios/suites/eq26_sweep.yaml

# Plant delays (plugin tracked_plant). "lag only": a 20 ms servo lag and 10 ms motion capture, no dead time.
# "published": the arm's whole delay is the 34 ms measured from servoj command to motion on a UR e-series
# (a 20 ms lag + 14 ms dead time) and 7 ms motion capture; "speedj": the same with ur_rtde's default speedJ
# acceleration of 0.5 rad/s^2. Sources in docs/eq26.md.
plants=(
  "lag only|plant.joint_command_delay=0 plant.mocap_latency=0.01 plant.joint_acceleration_limit=10"
  "published|plant.joint_command_delay=0.014 plant.mocap_latency=0.007 plant.joint_acceleration_limit=10"
  "speedj|plant.joint_command_delay=0.014 plant.mocap_latency=0.007 plant.joint_acceleration_limit=0.5"
)
readings=(lead gain)
n0s=(0 -0.05 -0.1 -0.3 -1)

cell() {  # cell FILE ROW-PREFIX COLUMN: one column of the markdown table row starting with ROW-PREFIX
  awk -F'|' -v row="$2" -v col="$3" 'index($0, row) == 1 { gsub(/^ +| +$/, "", $col); print $col; exit }' "$1"
}

mkdir -p "$out"
rows=""
for plant in "${plants[@]}"; do
  name="${plant%%|*}"
  sets=()
  for s in ${plant#*|}; do sets+=(--set "$s"); done
  for reading in "${readings[@]}"; do
    for n0 in "${n0s[@]}"; do
      dir="$out/${name// /_}/$reading/n0_$n0"
      mkdir -p "$dir"
      echo "eq26_sweep: $name, $reading, N0 = $n0" >&2
      "$emma" eval --suite "$suite" "${sets[@]}" --set f3b.n0_reading="$reading" --set f3b.n0="$n0" \
        -o "$dir" > /dev/null 2> "$dir/eval.log" || { echo "eq26_sweep: failed, see $dir/eval.log" >&2; exit 1; }
      t="$dir/tables.md"
      f3b3=$(cell "$t" "| F3B-P3 |" 3)
      fb3=$(cell "$t" "| FB-P3 |" 3)
      ratio=$(awk -v a="$f3b3" -v b="$fb3" 'BEGIN { printf "%.2f", a / b }')
      window=$(cell "$t" "| IV-B grasping during locomotion | EMMa |" 8)
      easy="$(cell "$t" "| grasp easy | 0.2 |" 4) $(cell "$t" "| grasp easy | 0.3 |" 4) $(cell "$t" "| grasp easy | 0.5 |" 4)"
      hard="$(cell "$t" "| grasp hard | 0.2 |" 4) $(cell "$t" "| grasp hard | 0.3 |" 4) $(cell "$t" "| grasp hard | 0.5 |" 4)"
      rows+="| $name | $reading | $n0 | $f3b3 | $fb3 | $ratio | $(cell "$t" "| F3B-P1 |" 3) | $(cell "$t" "| FB-P1 |" 3) | $window | $easy | $hard |"$'\n'
    done
  done
done
{
  echo "| plant | reading | N0 | F3B-P3 p_max (m) | FB-P3 p_max (m) | F3B-P3 / FB-P3 | F3B-P1 p_max (m) | FB-P1 p_max (m) | IV-B window max (mm, rad) | grasp easy 0.2 / 0.3 / 0.5 | grasp hard 0.2 / 0.3 / 0.5 |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  printf '%s' "$rows"
} > "$out/sweep.md"
cat "$out/sweep.md"
