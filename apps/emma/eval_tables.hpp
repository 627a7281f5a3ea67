// What `emma eval` writes once the suite has run: tables.md (shaped like the paper's Tables II, III, IV and
// the list of failed runs), runs.csv (a row per run), sigma_la.png/.svg/.pdf (the Sec. IV-D figure) and, when
// the suite names the paper's values, reproduction.md (reproduction.hpp). Deterministic: no timings.
#pragma once

#include <string>
#include <vector>

#include "emma/kernel/paper_values.hpp"
#include "emma/kernel/suite.hpp"
#include "eval_outcome.hpp"
#include "figure_format.hpp"

namespace emma::cli {

// `v` with `decimals` decimals, or "-" when it is not finite.
std::string fixed(double v, int decimals);

// Writes the files above into `output` (reproduction.md when `paper` is not null, the figure in `format`);
// returns tables.md's text. `suite_argument` is the --suite given.
std::string write_eval_reports(const std::string& output, const std::string& suite_argument,
                               const Suite& suite, const std::vector<Outcome>& runs, const PaperValues* paper,
                               FigureFormat format);

// Prints tables.md's text, how many runs succeeded and the files written (reproduction.md if
// `reproduction`) on stdout.
void print_eval_summary(const std::string& tables, const std::vector<Outcome>& runs,
                        const std::string& output, bool reproduction, FigureFormat format);

}  // namespace emma::cli
