// What an evaluation's results are results of, carried by its records so that the merge never mixes shards
// of different builds or inputs: the build's git revision (build_revision.hpp) and a hash of the inputs.
#pragma once

#include <string>
#include <vector>

#include "emma/kernel/suite.hpp"
#include "eval_suite.hpp"

namespace emma::cli {

// 16 hex digits of stable_hash over `made_by` (the arguments that shape the results: --suite, --robot,
// --set) and the bytes of each file the suite names: the suite, its paper values, every scenario with its
// OctoMap, every method's manifest with its URDF. What those files load in turn (plugin libraries) is the
// build's, under the git revision.
std::string config_hash(const Suite& suite, const std::vector<Prepared>& prepared,
                        const std::string& made_by);

}  // namespace emma::cli
