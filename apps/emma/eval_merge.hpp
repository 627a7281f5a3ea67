// `emma eval --merge IN... -o OUT`: the shard files of one evaluation (each IN a shard file, or a folder
// whose shard-*-of-*.jsonl are read) checked, then merged into OUT's tables.md, runs.csv, sigma_la.png and
// reproduction.md, the bytes the unsharded evaluation writes; each run's folder runs/ID is copied from beside
// its shard file when that is not OUT.
#pragma once

#include <string>
#include <vector>

#include "figure_format.hpp"

namespace emma::cli {

// Throws Error (exit 1) when a file is not a shard file or the files differ in git revision or config hash.
// When their runs are not the suite's runs exactly once each, prints which shards and runs are missing or
// duplicated and throws CLI::RuntimeError(kExitShardsIncomplete). The sigma_la figure is written in `format`.
void merge_shards(const std::vector<std::string>& inputs, const std::string& output, FigureFormat format);

}  // namespace emma::cli
