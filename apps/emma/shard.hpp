// Sharded evaluation (`emma eval --shard K/N`): which of a suite's runs a shard runs, and the file its
// records go to. Shards count from 1 (1/4 .. 4/4, as a SLURM array submitted with --array=1-N numbers its
// tasks). A run is in shard stable_hash(run id) mod N + 1: its shard depends on its id and N only, so a suite
// that grows moves none of its earlier runs to another shard.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace emma::cli {

struct Shard {
  int index = 1;  // K, 1 .. count
  int count = 1;  // N
};

// The environment's lookup (std::getenv in the command; a map in a test).
using EnvironmentLookup = std::function<const char*(const char*)>;

// --shard's value: "K/N"; "env": K and N from SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT (an array
// submitted as --array=1-N), else K from Kubernetes' JOB_COMPLETION_INDEX + 1 (it counts from 0 and gives
// no N: use "env/N"); "env/N": K from the environment, N given. Throws std::invalid_argument saying what is
// wrong.
Shard parse_shard(const std::string& text, const EnvironmentLookup& environment);

// --shard's check at parse time (a usage error, exit 2); rewrites "env" and "env/N" into "K/N".
CLI::Validator shard_option();

// The shard of `count` (1 .. count) that runs the run `run_id`.
int shard_of(const std::string& run_id, int count);

// "K/N".
std::string to_string(const Shard& shard);

// "shard-K-of-N.jsonl": the file of shard K's records in its output folder.
std::string shard_file_name(const Shard& shard);

}  // namespace emma::cli
