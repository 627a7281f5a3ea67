#!/usr/bin/env bash
# Fills CORPUS/<target>/ with each fuzz target's seeds: the repository's good and bad manifests, scenarios,
# suites and URDFs (sorted by content, not name: test data mixes them), OctoMaps made from a test world, and
# a few --poses CSVs. Idempotent: seeds are copied over, inputs libFuzzer added stay.
#
#   tests/fuzz/seed_corpus.sh CORPUS BUILD_DIR      (BUILD_DIR: an EMMA_FUZZ build, for make_octomap_seeds)
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 CORPUS BUILD_DIR" >&2; exit 2; }
corpus="$1"
build="$2"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
yaml_files=$(find robots scenarios tests/data -name '*.yaml' | sort)

seed() {  # seed <target> <files...>
  local target="$1"
  shift
  mkdir -p "$corpus/$target"
  for f in "$@"; do cp "$f" "$corpus/$target/seed_$(echo "$f" | tr '/' '_')"; done
}

# A manifest's robot: is a map, a scenario's a path; a suite has methods:.
# shellcheck disable=SC2086
seed fuzz_manifest $(grep -lE '^robot:[[:space:]]*(#.*)?$' $yaml_files)
# shellcheck disable=SC2086
seed fuzz_scenario $(grep -lE '^robot:[[:space:]]*[^[:space:]#]' $yaml_files)
# shellcheck disable=SC2086
seed fuzz_suite $(grep -l '^methods:' $yaml_files)
seed fuzz_urdf $(find robots tests/data -name '*.urdf' | sort)

mkdir -p "$corpus/fuzz_poses_csv"
printf 'x,y,z,roll,pitch,yaw\n0.9,0.1,0.9,3.0,0.1,0.2\n' >"$corpus/fuzz_poses_csv/seed_six_columns.csv"
printf '# poses with a base\n0.9,0.1,0.9,3.0,0.1,0.2,1.0,-2.0,0.5\n1e-3, -4.5e2 ,0,0,0,0\n' \
  >"$corpus/fuzz_poses_csv/seed_nine_columns.csv"
seed fuzz_poses_csv tests/data/worlds/heights.csv

mkdir -p "$corpus/fuzz_octomap"
"$build/bin/make_octomap_seeds" tests/data/worlds/primitives.yaml "$corpus/fuzz_octomap"
for target in "$corpus"/*/; do echo "seed_corpus: $(basename "$target"): $(find "$target" -name 'seed_*' -o -name 'primitives.*' | wc -l) seeds"; done
