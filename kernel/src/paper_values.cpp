#include "emma/kernel/paper_values.hpp"

#include <algorithm>

#include "yaml_reader.hpp"

namespace emma {
namespace {

PaperFigure::Kind parse_figure_kind(const yaml::Field& f) {
  const std::string kind = f.as_string();
  if (kind == "metrics") return PaperFigure::Kind::kMetrics;
  if (kind == "success_rate") return PaperFigure::Kind::kSuccessRate;
  if (kind == "ablation") return PaperFigure::Kind::kAblation;
  if (kind == "outcome") return PaperFigure::Kind::kOutcome;
  f.fail("kind must be metrics, success_rate, ablation or outcome, not '" + kind + "'");
}

// A row's value: a number, or for an outcome `success` / `failure`.
double parse_paper_value(const yaml::Field& f, PaperFigure::Kind kind) {
  if (kind != PaperFigure::Kind::kOutcome) return f.as_double();
  const std::string outcome = f.as_string();
  if (outcome != "success" && outcome != "failure")
    f.fail("an outcome is success or failure, not '" + outcome + "'");
  return outcome == "success" ? 1.0 : 0.0;
}

PaperFigure parse_paper_figure(const yaml::Field& f, const PaperValues& values) {
  f.expect_map();
  f.check_keys({"name", "entry", "kind", "metrics", "v_max", "trials", "rows", "ratios", "note"});
  PaperFigure fig;
  fig.where = f.where();
  fig.name = f.child("name").as_string();
  fig.entry = f.child("entry").as_string();
  fig.kind = parse_figure_kind(f.child("kind"));
  if (f.has("note")) fig.note = f.child("note").as_string();
  const bool with_metrics =
      fig.kind == PaperFigure::Kind::kMetrics || fig.kind == PaperFigure::Kind::kAblation;
  if (with_metrics) {
    const yaml::Field m = f.child("metrics");
    m.expect_sequence();
    for (std::size_t i = 0; i < m.node.size(); ++i) {
      const std::string name = m.element(i).as_string();
      if (values.units.find(name) == values.units.end())
        m.element(i).fail("metric '" + name + "' has no unit in `units`");
      fig.metrics.push_back(name);
    }
  } else if (f.has("metrics")) {
    f.child("metrics").fail("only metrics and ablation figures have metrics");
  }
  if (f.has("v_max")) {
    const yaml::Field v = f.child("v_max");
    v.expect_sequence();
    for (std::size_t i = 0; i < v.node.size(); ++i)
      fig.v_max.push_back(yaml::read_positive(v.element(i), "v_max"));
  }
  if (fig.kind == PaperFigure::Kind::kSuccessRate) {
    if (fig.v_max.empty()) f.child("v_max").fail("a success_rate figure needs its speeds");
    const long long trials = f.child("trials").as_int();
    if (trials < 1) f.child("trials").fail("trials must be at least 1");
    fig.trials = static_cast<int>(trials);
  }
  if (fig.kind == PaperFigure::Kind::kOutcome && fig.v_max.size() > 1)
    f.child("v_max").fail("an outcome is at one speed or at the entry's every speed");
  const std::size_t width = with_metrics                                  ? fig.metrics.size()
                            : fig.kind == PaperFigure::Kind::kSuccessRate ? fig.v_max.size()
                                                                          : 1;
  const yaml::Field rows = f.child("rows");
  rows.expect_map();
  for (const auto& kv : rows.node) {
    PaperFigure::Row row;
    row.name = rows.key(kv.first);
    const yaml::Field r = rows.child(row.name);
    if (fig.kind == PaperFigure::Kind::kOutcome) {
      row.values.push_back(parse_paper_value(r, fig.kind));
      row.text.push_back(r.as_string());
    } else {
      r.expect_sequence();
      if (r.node.size() != width)
        r.fail("the row has " + std::to_string(r.node.size()) + " values for " + std::to_string(width) +
               (with_metrics ? " metrics" : " speeds"));
      for (std::size_t i = 0; i < r.node.size(); ++i) {
        row.values.push_back(parse_paper_value(r.element(i), fig.kind));
        row.text.push_back(r.element(i).as_string());
      }
    }
    fig.rows.push_back(std::move(row));
  }
  if (fig.rows.empty()) rows.fail("a figure needs at least one row");
  if (f.has("ratios")) {
    const yaml::Field ratios = f.child("ratios");
    if (fig.kind != PaperFigure::Kind::kAblation) ratios.fail("only ablation figures have ratios");
    ratios.expect_sequence();
    for (std::size_t i = 0; i < ratios.node.size(); ++i) {
      const yaml::Field pair = ratios.element(i);
      pair.expect_sequence();
      if (pair.node.size() != 2) pair.fail("a ratio is [numerator row, denominator row]");
      std::pair<std::string, std::string> ratio{pair.element(0).as_string(), pair.element(1).as_string()};
      for (const std::string& name : {ratio.first, ratio.second})
        if (std::none_of(fig.rows.begin(), fig.rows.end(),
                         [&](const PaperFigure::Row& r) { return r.name == name; }))
          pair.fail("the ratio names '" + name + "', which is not a row of this figure");
      fig.ratios.push_back(ratio);
    }
  }
  return fig;
}

}  // namespace

const std::vector<std::string>& paper_metric_names() {
  static const std::vector<std::string> names{"sigma_la", "sigma_aa", "kappa_max", "p_max",
                                              "v_mean",   "v_max",    "a_mean",    "a_max"};
  return names;
}

PaperValues load_paper_values(const std::string& path) {
  const yaml::Field root = yaml::load_file(path);
  root.expect_map();
  root.check_keys({"paper", "units", "figures", "plots_only"});
  PaperValues v;
  v.file = path;
  v.paper = root.child("paper").as_string();
  const yaml::Field units = root.child("units");
  units.expect_map();
  for (const auto& kv : units.node) {
    const std::string name = units.key(kv.first);
    const std::vector<std::string>& known = paper_metric_names();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      const std::string hint = yaml::closest_match(name, known);
      units.child(name).fail("unknown metric '" + name + "'" +
                             (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
    }
    v.units[name] = units.child(name).as_string();
  }
  const yaml::Field figures = root.child("figures");
  figures.expect_sequence();
  for (std::size_t i = 0; i < figures.node.size(); ++i)
    v.figures.push_back(parse_paper_figure(figures.element(i), v));
  if (root.has("plots_only")) {
    const yaml::Field plots = root.child("plots_only");
    plots.expect_sequence();
    for (std::size_t i = 0; i < plots.node.size(); ++i) v.plots_only.push_back(plots.element(i).as_string());
  }
  return v;
}

}  // namespace emma
