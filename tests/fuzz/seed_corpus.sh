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
mapfile -t yaml_files < <(find robots scenarios tests/data -name '*.yaml' | sort)

seed() {  # seed <target> <files...>
  local target="$1"
  shift
  mkdir -p "$corpus/$target"
  for f in "$@"; do cp "$f" "$corpus/$target/seed_$(echo "$f" | tr '/' '_')"; done
}

seed_matching() {  # seed_matching <target> <extended regex a line of the YAML file matches>
  local files
  mapfile -t files < <(grep -lE "$2" "${yaml_files[@]}")
  seed "$1" "${files[@]}"
}

# A manifest's robot: is a map, a scenario's a path; a suite has methods:.
seed_matching fuzz_manifest '^robot:[[:space:]]*(#.*)?$'
seed_matching fuzz_scenario '^robot:[[:space:]]*[^[:space:]#]'
seed_matching fuzz_suite '^methods:'
mapfile -t urdfs < <(find robots tests/data -name '*.urdf' | sort)
seed fuzz_urdf "${urdfs[@]}"

mkdir -p "$corpus/fuzz_poses_csv"
printf 'x,y,z,roll,pitch,yaw\n0.9,0.1,0.9,3.0,0.1,0.2\n' >"$corpus/fuzz_poses_csv/seed_six_columns.csv"
printf '# poses with a base\n0.9,0.1,0.9,3.0,0.1,0.2,1.0,-2.0,0.5\n1e-3, -4.5e2 ,0,0,0,0\n' \
  >"$corpus/fuzz_poses_csv/seed_nine_columns.csv"
seed fuzz_poses_csv tests/data/worlds/heights.csv

mkdir -p "$corpus/fuzz_octomap"
"$build/bin/make_octomap_seeds" tests/data/worlds/primitives.yaml "$corpus/fuzz_octomap"
for target in "$corpus"/*/; do echo "seed_corpus: $(basename "$target"): $(find "$target" -name 'seed_*' -o -name 'primitives.*' | wc -l) seeds"; done
