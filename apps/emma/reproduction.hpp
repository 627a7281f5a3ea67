// DIR/reproduction.md of `emma eval`: each figure the paper reports (PaperValues, from the suite's
// `paper_values` file) beside ours for the methods (or ablation variants) of the same names, with a verdict
// per figure group: whether the methods rank as in the paper, and for the ablation its ratios.
#pragma once

#include <string>
#include <vector>

#include "emma/kernel/paper_values.hpp"
#include "eval_outcome.hpp"

namespace emma::cli {

// Deterministic: the same runs give the same text.
std::string reproduction_markdown(const PaperValues& paper, const std::vector<Outcome>& runs);

}  // namespace emma::cli
