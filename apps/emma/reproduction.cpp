#include "reproduction.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "eval_tables.hpp"

namespace emma::cli {
namespace {

using Kind = PaperFigure::Kind;
constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

double metric_value(const RunMetrics& m, const std::string& name) {
  if (name == "sigma_la") return m.sigma_la;
  if (name == "sigma_aa") return m.sigma_aa;
  if (name == "kappa_max") return m.kappa_max;
  if (name == "p_max") return m.p_max;
  if (name == "v_mean") return m.v_mean;
  if (name == "v_max") return m.v_max;
  if (name == "a_mean") return m.a_mean;
  if (name == "a_max") return m.a_max;
  return kMissing;  // load_paper_values admits only the names above
}

// The runs of a figure's entry for one row: a method (the first trial, as in Table II), a variant, or every
// trial at `v` (v <= 0: at every speed).
std::vector<const Outcome*> runs_of(const std::vector<Outcome>& runs, const PaperFigure& fig,
                                    const std::string& row, double v, bool all_trials) {
  std::vector<const Outcome*> out;
  for (const Outcome& o : runs) {
    if (o.entry != fig.entry) continue;
    if (fig.kind == Kind::kAblation ? o.variant != row : o.method != row) continue;
    if (v > 0.0 && std::abs(o.v_max - v) > 1e-9) continue;
    if (!all_trials && o.trial != 0) continue;
    out.push_back(&o);
  }
  return out;
}

int decimals_of(const std::string& text) {
  const std::size_t dot = text.find('.');
  return dot == std::string::npos ? 0 : static_cast<int>(text.size() - dot - 1);
}

// The rows ordered by value, best (smallest, or largest with `descending`) first: "EMMa < GP = ReDyn".
// Empty when a value is missing.
std::string order(const std::vector<std::string>& names, const std::vector<double>& values, bool descending) {
  if (std::any_of(values.begin(), values.end(), [](double x) { return !std::isfinite(x); })) return "";
  std::vector<std::size_t> idx(names.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return descending ? values[a] > values[b] : values[a] < values[b];
  });
  std::string s = names[idx[0]];
  for (std::size_t k = 1; k < idx.size(); ++k)
    s += (values[idx[k]] == values[idx[k - 1]] ? " = " : descending ? " > " : " < ") + names[idx[k]];
  return s;
}

// One comparison line, and whether it agrees.
struct Check {
  std::string what, paper, ours;
  bool agrees() const { return !ours.empty() && paper == ours; }
};

std::string verdict(const std::vector<Check>& checks, const char* unit) {
  std::string lines, differ;
  int agree = 0, missing = 0;
  for (const Check& c : checks) {
    lines += fmt::format("- {}: paper {}; ours {}\n", c.what, c.paper, c.ours.empty() ? "(not run)" : c.ours);
    if (c.ours.empty())
      ++missing;
    else if (c.agrees())
      ++agree;
    else
      differ += (differ.empty() ? "" : ", ") + c.what;
  }
  std::string v;
  if (missing == static_cast<int>(checks.size()))
    v = "not run in this suite";
  else if (differ.empty())
    v = fmt::format("same order as the paper ({} of {} {})", agree, checks.size(), unit);
  else
    v = fmt::format("differs: {} of {} {} ordered otherwise ({})", checks.size() - agree - missing,
                    checks.size(), unit, differ);
  return lines + "\n**Verdict: " + v + ".**\n";
}

std::vector<std::string> row_names(const PaperFigure& fig) {
  std::vector<std::string> names;
  for (const PaperFigure::Row& r : fig.rows) names.push_back(r.name);
  return names;
}

std::string with_unit(const PaperValues& paper, const std::string& metric) {
  return metric + " (" + paper.units.at(metric) + ")";
}

// Table II, Sec. IV-D and Table IV: per row and metric, the paper's value and ours; the ranking per metric;
// for the ablation, its ratios.
std::string metrics_section(const PaperValues& paper, const PaperFigure& fig,
                            const std::vector<Outcome>& runs) {
  const std::vector<std::string> names = row_names(fig);
  std::vector<std::vector<double>> ours(fig.rows.size(), std::vector<double>(fig.metrics.size(), kMissing));
  for (std::size_t r = 0; r < fig.rows.size(); ++r) {
    const std::vector<const Outcome*> found = runs_of(runs, fig, fig.rows[r].name, 0.0, false);
    if (found.empty()) continue;
    for (std::size_t k = 0; k < fig.metrics.size(); ++k)
      ours[r][k] = metric_value(found.front()->metrics, fig.metrics[k]);
  }
  std::string t = fig.kind == Kind::kAblation ? "| variant |" : "| method |";
  std::string rule = "|---|";
  for (const std::string& m : fig.metrics) {
    t += fmt::format(" {} paper | ours |", with_unit(paper, m));
    rule += "---|---|";
  }
  t += "\n" + rule + "\n";
  for (std::size_t r = 0; r < fig.rows.size(); ++r) {
    t += "| " + fig.rows[r].name + " |";
    for (std::size_t k = 0; k < fig.metrics.size(); ++k)
      t +=
          fmt::format(" {} | {} |", fig.rows[r].text[k], fixed(ours[r][k], decimals_of(fig.rows[0].text[k])));
    t += "\n";
  }
  std::vector<Check> checks;
  for (std::size_t k = 0; k < fig.metrics.size(); ++k) {
    std::vector<double> p, o;
    for (std::size_t r = 0; r < fig.rows.size(); ++r) {
      p.push_back(fig.rows[r].values[k]);
      o.push_back(ours[r][k]);
    }
    checks.push_back({fig.metrics[k], order(names, p, false), order(names, o, false)});
  }
  t += "\nOrder, smallest first:\n\n" + verdict(checks, "metrics");
  if (fig.ratios.empty()) return t;
  const auto row_index = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  t += "\nRatios (paper / ours):\n\n| ratio |";
  rule = "|---|";
  for (const std::string& m : fig.metrics) {
    t += " " + m + " |";
    rule += "---|";
  }
  t += "\n" + rule + "\n";
  int below_both = 0, compared = 0;
  for (const auto& [a, b] : fig.ratios) {
    t += "| " + a + " / " + b + " |";
    for (std::size_t k = 0; k < fig.metrics.size(); ++k) {
      const double p = fig.rows[row_index(a)].values[k] / fig.rows[row_index(b)].values[k];
      const double o = ours[row_index(a)][k] / ours[row_index(b)][k];
      t += fmt::format(" {} / {} |", fixed(p, 2), fixed(o, 2));
      if (std::isfinite(o)) {
        ++compared;
        below_both += (p < 1.0) == (o < 1.0) ? 1 : 0;
      }
    }
    t += "\n";
  }
  t += fmt::format("\n**Ratios: on the same side of 1 as the paper's in {} of {} cells.**\n", below_both,
                   compared);
  return t;
}

// Table III: per method and speed, the paper's rate and our successes / trials; the ranking per speed.
std::string success_section(const PaperFigure& fig, const std::vector<Outcome>& runs) {
  std::string t = "| method |", rule = "|---|";
  for (double v : fig.v_max) {
    t += fmt::format(" <= {} m/s paper | ours |", v);
    rule += "---|---|";
  }
  t += "\n" + rule + "\n";
  std::vector<std::vector<double>> rate(fig.rows.size(), std::vector<double>(fig.v_max.size(), kMissing));
  for (std::size_t r = 0; r < fig.rows.size(); ++r) {
    t += "| " + fig.rows[r].name + " |";
    for (std::size_t k = 0; k < fig.v_max.size(); ++k) {
      const std::vector<const Outcome*> found = runs_of(runs, fig, fig.rows[r].name, fig.v_max[k], true);
      const auto ok =
          std::count_if(found.begin(), found.end(), [](const Outcome* o) { return o->success(); });
      if (!found.empty()) rate[r][k] = 100.0 * static_cast<double>(ok) / static_cast<double>(found.size());
      t += fmt::format(" {}% ({}/{}) | {} |", fig.rows[r].text[k],
                       std::lround(fig.rows[r].values[k] * fig.trials / 100.0), fig.trials,
                       found.empty() ? std::string("-") : fmt::format("{}/{}", ok, found.size()));
    }
    t += "\n";
  }
  std::vector<Check> checks;
  for (std::size_t k = 0; k < fig.v_max.size(); ++k) {
    std::vector<double> p, o;
    for (std::size_t r = 0; r < fig.rows.size(); ++r) {
      p.push_back(fig.rows[r].values[k]);
      o.push_back(rate[r][k]);
    }
    checks.push_back({fmt::format("<= {} m/s", fig.v_max[k]), order(row_names(fig), p, true),
                      order(row_names(fig), o, true)});
  }
  return t + "\nOrder, most successful first:\n\n" + verdict(checks, "speeds");
}

// A result the paper states in words: each method's success or failure against ours (more than half of
// its runs at the figure's speed succeeded).
std::string outcome_section(const PaperFigure& fig, const std::vector<Outcome>& runs) {
  std::string t = "| method | paper | ours |\n|---|---|---|\n", differ;
  int compared = 0;
  for (const PaperFigure::Row& row : fig.rows) {
    const std::vector<const Outcome*> found =
        runs_of(runs, fig, row.name, fig.v_max.empty() ? 0.0 : fig.v_max[0], true);
    const auto ok = std::count_if(found.begin(), found.end(), [](const Outcome* o) { return o->success(); });
    std::string ours = "-";
    if (!found.empty()) {
      const bool success = 2 * ok > static_cast<long>(found.size());
      ours = fmt::format("{} ({}/{} succeeded)", success ? "success" : "failure", ok, found.size());
      ++compared;
      if (success != (row.values[0] > 0.5))
        differ += fmt::format("{}{} {} here, {} in the paper", differ.empty() ? "" : "; ", row.name,
                              success ? "succeeds" : "fails", row.values[0] > 0.5 ? "succeeds" : "fails");
    }
    t += fmt::format("| {} | {} | {} |\n", row.name, row.text[0], ours);
  }
  const std::string v = compared == 0    ? "not run in this suite"
                        : differ.empty() ? fmt::format("same outcome as the paper ({} methods)", compared)
                                         : "differs: " + differ;
  return t + "\n**Verdict: " + v + ".**\n";
}

}  // namespace

std::string reproduction_markdown(const PaperValues& paper, const std::vector<Outcome>& runs) {
  std::string t = fmt::format(
      "# Reproduction: the paper's figures beside ours\n\nPaper: {}. Its values from `{}`, transcribed from "
      "its tables and text; ours from this evaluation (the suite's runs of the methods or variants of the "
      "same names; simulations: the first trial; success rates: every trial at that speed). Every metric: "
      "smaller is better (docs/metrics.md has our definitions). A ranking agrees when the methods come in "
      "the same order with the same ties.\n\n",
      paper.paper, std::filesystem::path(paper.file).filename().string());
  for (const PaperFigure& fig : paper.figures) {
    t += "## " + fig.name + "\n\nSuite entry: `" + fig.entry + "`." +
         (fig.note.empty() ? "" : " " + fig.note + ".") + "\n\n";
    if (fig.kind == Kind::kSuccessRate)
      t += success_section(fig, runs);
    else if (fig.kind == Kind::kOutcome)
      t += outcome_section(fig, runs);
    else
      t += metrics_section(paper, fig, runs);
    t += "\n";
  }
  if (!paper.plots_only.empty()) {
    t += "## Not compared: given only as plots, or not reported\n\n";
    for (const std::string& p : paper.plots_only) t += "- " + p + "\n";
  }
  return t;
}

}  // namespace emma::cli
