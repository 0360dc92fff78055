#include "coupling/interface_accelerator.hpp"

#include <Eigen/QR>
#include <sstream>
#include <stdexcept>

namespace mpsfem::coupling {

CouplingScheme parse_coupling_scheme(const std::string& s) {
  if (s == "staggered") return CouplingScheme::staggered;
  if (s == "aitken") return CouplingScheme::aitken;
  if (s == "iqn_ils") return CouplingScheme::iqn_ils;
  throw std::invalid_argument("unknown coupling scheme '" + s + "' (staggered, aitken, iqn_ils)");
}

std::string to_string(CouplingScheme s) {
  switch (s) {
    case CouplingScheme::staggered: return "staggered";
    case CouplingScheme::aitken: return "aitken";
    case CouplingScheme::iqn_ils: return "iqn_ils";
  }
  return "?";
}

std::string SubiterationOptions::describe_convergence() const {
  std::ostringstream os;
  os << "|r|/|d - d_n| <= " << tolerance;
  if (absolute_tolerance > 0) os << " or RMS |r| per node <= " << absolute_tolerance << " m";
  if (absolute_rate_tolerance > 0) os << " or RMS |r| per node <= " << absolute_rate_tolerance << " m/s * dt";
  return os.str();
}

AitkenRelaxation::AitkenRelaxation(double omega0) : omega0_(omega0), omega_(omega0) {}

void AitkenRelaxation::start_step() {
  omega_ = omega0_;
  last_residual_.resize(0);
}

Eigen::VectorXd AitkenRelaxation::next(const Eigen::VectorXd& trial, const Eigen::VectorXd& output) {
  const Eigen::VectorXd r = output - trial;
  if (last_residual_.size() == r.size()) {
    const Eigen::VectorXd dr = r - last_residual_;
    const double dr2 = dr.squaredNorm();
    if (dr2 > 0) omega_ = -omega_ * last_residual_.dot(dr) / dr2;
  }
  last_residual_ = r;
  return trial + omega_ * r;
}

IqnIls::IqnIls(double omega0, int reuse_steps, double filter_tolerance)
    : omega0_(omega0), filter_tolerance_(filter_tolerance), reuse_steps_(reuse_steps) {}

void AitkenRelaxation::archive(StateArchive& a) {
  a.value("omega", omega_);
  a.vector("last_residual", last_residual_);
}

void IqnIls::archive(StateArchive& a) {
  a.value("step", step_);
  std::size_t n = columns_.size();
  a.value("columns", n);
  if (a.loading()) columns_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    StateArchive::Scope column(a, "column_" + std::to_string(k));
    a.vector("dr", columns_[k].dr);
    a.vector("dx", columns_[k].dx);
    a.value("step", columns_[k].step);
  }
  a.vector("last_residual", last_residual_);
  a.vector("last_output", last_output_);
}

void IqnIls::start_step() {
  ++step_;
  while (!columns_.empty() && columns_.back().step < step_ - reuse_steps_) columns_.pop_back();
  last_residual_.resize(0);
  last_output_.resize(0);
}

int IqnIls::columns() const { return static_cast<int>(columns_.size()); }

void IqnIls::abandon_step() {
  while (!columns_.empty() && columns_.front().step == step_) columns_.pop_front();  // newest first
  last_residual_.resize(0);
  last_output_.resize(0);
}

Eigen::VectorXd IqnIls::next(const Eigen::VectorXd& trial, const Eigen::VectorXd& output) {
  const Eigen::VectorXd r = output - trial;
  if (last_residual_.size() == r.size()) {
    Eigen::VectorXd dr = r - last_residual_;
    if (!(dr.norm() > filter_tolerance_ * r.norm())) {
      // Stagnation: the last update did not change the residual, so the model (unchanged once
      // the filter drops the zero column) would propose the same trial again. Restart it with a
      // relaxation step (measured: the gate's first step at dp = 1 mm stalled at |r|/|d| = 1.00006).
      columns_.clear();
      last_residual_ = r;
      last_output_ = output;
      return trial + omega0_ * r;
    }
    columns_.push_front({std::move(dr), output - last_output_, step_});
  }
  last_residual_ = r;
  last_output_ = output;
  // At most n columns are independent in n dimensions: the oldest beyond that go (a small system
  // with reused columns had more columns than rows, and R = topRows(columns) read past the QR's
  // rows; found by the sanitizer build's Eigen assertions, session 11).
  while (columns_.size() > static_cast<std::size_t>(r.size())) columns_.pop_back();
  // QR filter (Haelterman et al. 2016, QR1): drop a column whose R diagonal is below the tolerance
  // relative to |R|_F (the oldest such column: they are newest first), and factorize again.
  while (!columns_.empty()) {
    Eigen::MatrixXd V(r.size(), static_cast<Eigen::Index>(columns_.size()));
    for (std::size_t k = 0; k < columns_.size(); ++k) V.col(static_cast<Eigen::Index>(k)) = columns_[k].dr;
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(V);
    const Eigen::MatrixXd R = qr.matrixQR().topRows(V.cols()).triangularView<Eigen::Upper>();
    const double scale = R.norm();
    Eigen::Index drop = -1;
    for (Eigen::Index k = 0; k < V.cols(); ++k)
      if (!(std::abs(R(k, k)) >= filter_tolerance_ * scale)) drop = k;
    if (drop >= 0) {
      columns_.erase(columns_.begin() + drop);
      continue;
    }
    const Eigen::VectorXd c = qr.solve(Eigen::VectorXd(-r));
    Eigen::VectorXd x = trial + r;
    for (std::size_t k = 0; k < columns_.size(); ++k) x += c[static_cast<Eigen::Index>(k)] * columns_[k].dx;
    return x;
  }
  return trial + omega0_ * r;  // no columns yet: constant relaxation
}

std::unique_ptr<InterfaceAccelerator> make_accelerator(const SubiterationOptions& o) {
  switch (o.scheme) {
    case CouplingScheme::aitken: return std::make_unique<AitkenRelaxation>(o.omega0);
    case CouplingScheme::iqn_ils: return std::make_unique<IqnIls>(o.omega0, o.reuse_steps, o.filter_tolerance);
    case CouplingScheme::staggered: break;
  }
  throw std::invalid_argument("coupling: the staggered scheme has no accelerator");
}

}  // namespace mpsfem::coupling
