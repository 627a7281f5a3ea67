#include "emma/kernel/path_problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "emma/kernel/math/so3.hpp"

namespace emma {

namespace {
constexpr int kMaxStencil = 8;
constexpr int kDim = kWaypointTangentDim;
}  // namespace

PathProblem::PathProblem(Path& path, std::vector<CostTerm> terms, const PathProblemOptions& options)
    : path_(path), terms_(std::move(terms)), options_(options) {
  const int n = static_cast<int>(path_.size());
  if (n < 1) throw std::invalid_argument("path problem: the path is empty");
  if (!(options_.dt > 0.0)) throw std::invalid_argument("path problem: dt must be > 0");
  const PathView view{path_.data(), n};
  std::size_t scratch = 0;
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    const Cost* cost = terms_[t].cost;
    if (cost == nullptr)
      throw std::invalid_argument("path problem: term '" + terms_[t].name + "' has no cost");
    if (!(terms_[t].weight >= 0.0) || !std::isfinite(terms_[t].weight))
      throw std::invalid_argument("path problem: term '" + terms_[t].name +
                                  "' has a weight that is not >= 0");
    const CostShape s = cost->shape();
    if (s.residual_size < 1 || s.stencil_first > 0 || s.stencil_last < 0 || s.stencil_size() > kMaxStencil)
      throw std::invalid_argument("path problem: term '" + terms_[t].name + "' declares an unusable shape");
    weight_roots_.push_back(std::sqrt(terms_[t].weight));
    workspaces_.push_back(cost->make_workspace(n));
    // The multipliers and active sets are read by applies() only after a first prepare().
    cost->prepare(view, *workspaces_.back());
    for (int i = -s.stencil_first; i + s.stencil_last < n; ++i) {
      if (!cost->applies(view, i, *workspaces_.back())) continue;
      blocks_.push_back(
          Block{{s.residual_size, i + s.stencil_first, s.stencil_size()}, static_cast<int>(t), i});
    }
    scratch = std::max(scratch, static_cast<std::size_t>(s.residual_size * s.stencil_size() * kDim));
  }
  jacobian_scratch_.assign(scratch, 0.0);
  free_.assign(static_cast<std::size_t>(n) * kDim, 1);
  for (int i = 0; i < n; ++i) {
    const bool hold_all = (i == 0 && options_.hold_first) || (i == n - 1 && options_.hold_last);
    // Eq. (13): fixed-pose vertices keep their EE pose (components 0..5); the base stays free.
    const int held = hold_all ? kDim : (path_[i].flags & kWaypointFixed) ? 6 : 0;
    std::fill_n(free_.begin() + static_cast<std::ptrdiff_t>(i) * kDim, held, std::uint8_t{0});
  }
  saved_ee_.resize(n);
  saved_base_.resize(n);
}

PathProblem::~PathProblem() = default;

void PathProblem::prepare_iteration() {
  const PathView view{path_.data(), static_cast<int>(path_.size())};
  for (std::size_t t = 0; t < terms_.size(); ++t) terms_[t].cost->prepare(view, *workspaces_[t]);
}

Status PathProblem::evaluate(int r, double* residuals, double* jacobian) {
  const Block& b = blocks_[r];
  const CostTerm& term = terms_[b.term];
  const int rows = b.shape.rows, span = b.shape.block_span;
  const Waypoint* stencil[kMaxStencil];
  for (int k = 0; k < span; ++k) stencil[k] = &path_[b.shape.first_block + k];
  const CostInput input{stencil, b.index, static_cast<int>(path_.size()), options_.dt, options_.field};
  double* blocks[kMaxStencil];
  for (int k = 0; k < span; ++k) blocks[k] = jacobian_scratch_.data() + k * rows * kDim;
  const Status status =
      term.cost->evaluate(input, residuals, jacobian ? blocks : nullptr, *workspaces_[b.term]);
  if (status != Status::kOk) return status;
  const double w = weight_roots_[b.term];
  for (int row = 0; row < rows; ++row) {
    residuals[row] *= w;
    if (!std::isfinite(residuals[row])) return Status::kDiverged;
  }
  if (jacobian != nullptr) {
    // Cost blocks are rows x 9 each; the problem's layout is one rows x (span * 9) row-major matrix.
    const int cols = span * kDim;
    for (int k = 0; k < span; ++k)
      for (int row = 0; row < rows; ++row)
        for (int c = 0; c < kDim; ++c) jacobian[row * cols + k * kDim + c] = w * blocks[k][row * kDim + c];
  }
  return Status::kOk;
}

void PathProblem::retract(const double* delta) {
  double masked[kDim];
  for (std::size_t i = 0; i < path_.size(); ++i) {
    const double* d = delta + i * kDim;
    const std::uint8_t* f = free_.data() + i * kDim;
    for (int c = 0; c < kDim; ++c) masked[c] = f[c] ? d[c] : 0.0;
    emma::retract(path_[i], masked);
  }
}

void PathProblem::save_state() {
  for (std::size_t i = 0; i < path_.size(); ++i) {
    saved_ee_[i] = path_[i].ee;
    saved_base_[i] = path_[i].base;
  }
}

void PathProblem::restore_state() {
  for (std::size_t i = 0; i < path_.size(); ++i) {
    path_[i].ee = saved_ee_[i];
    path_[i].base = saved_base_[i];
  }
}

void PathProblem::chart_gradient(const double* delta, double* gradient) const {
  // Only the EE rotation (components 3..5) is not additive: R = Exp(delta_r) R0 (emma::retract).
  for (std::size_t i = 0; i < path_.size(); ++i) {
    const Eigen::Map<const Eigen::Vector3d> phi(delta + i * kDim + 3);
    Eigen::Map<Eigen::Vector3d> g(gradient + i * kDim + 3);
    g = so3::left_jacobian_transpose_times(phi, g);
  }
}

std::vector<double> PathProblem::term_costs() {
  std::vector<double> costs(terms_.size(), 0.0);
  std::vector<double> r(16);
  for (int b = 0; b < residual_block_count(); ++b) {
    const int rows = blocks_[b].shape.rows;
    if (static_cast<int>(r.size()) < rows) r.resize(rows);
    if (evaluate(b, r.data(), nullptr) != Status::kOk) {
      costs[blocks_[b].term] = HUGE_VAL;
      continue;
    }
    for (int k = 0; k < rows; ++k) costs[blocks_[b].term] += r[k] * r[k];
  }
  return costs;
}

std::vector<int> PathProblem::term_block_counts() const {
  std::vector<int> counts(terms_.size(), 0);
  for (const Block& b : blocks_) ++counts[b.term];
  return counts;
}

}  // namespace emma
