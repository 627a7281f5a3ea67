// The shard file of `emma eval --shard K/N -o DIR`: DIR/shard-K-of-N.jsonl, JSON lines (docs/evaluation.md).
// Line 1, the header: the shard, the git revision and config hash, and what the merge needs of the suite (its
// name, description, methods, arguments, paper values file and every run id in suite order). Then one record
// per run of the shard, in suite order: its id, the git revision and config hash again, and every field of
// Outcome that tables.md, runs.csv, reproduction.md and sigma_la.png read. Numbers round-trip exactly
// (non-finite ones as "nan", "inf", "-inf"); nothing is timed, so a rerun of a shard writes the same bytes.
#pragma once

#include <string>
#include <vector>

#include "eval_outcome.hpp"
#include "shard.hpp"

namespace emma::cli {

struct ShardHeader {
  Shard shard;
  std::string git_revision, config_hash;
  std::string suite_name, suite_description;
  std::string made_by;       // the arguments, as tables.md's "Made by" line shows them
  std::string paper_values;  // absolute path, or empty
  std::vector<std::string> methods;
  std::vector<std::string> run_ids;  // every run of the suite, in suite order
};

struct ShardFile {
  std::string path;
  ShardHeader header;
  std::vector<Outcome> records;  // in the file's order
};

void write_shard_file(const std::string& path, const ShardHeader& header, const std::vector<Outcome>& runs);

// Throws Error naming the file, the line and what is wrong with it: not a shard file, a missing or mistyped
// field, a record whose git revision or config hash is not its header's.
ShardFile read_shard_file(const std::string& path);

}  // namespace emma::cli
