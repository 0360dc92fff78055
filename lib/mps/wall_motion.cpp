#include "mps/wall_motion.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace mpsfem::mps {

template <int dim>
PolynomialTranslation<dim>::PolynomialTranslation(std::vector<double> c, Vec<dim> direction, double t0, double t1)
    : c_(std::move(c)), dir_(direction.normalized()), t0_(t0), t1_(t1) {}

namespace {
double poly(const std::vector<double>& c, double t) {
  double s = 0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) s = s * t + *it;
  return s;
}
double dpoly(const std::vector<double>& c, double t) {
  double s = 0;
  for (std::size_t k = c.size(); k-- > 1;) s = s * t + static_cast<double>(k) * c[k];
  return s;
}
}  // namespace

template <int dim> double PolynomialTranslation<dim>::displacement(double t) const {
  return std::max(0.0, poly(c_, std::clamp(t, t0_, t1_)));
}
template <int dim> double PolynomialTranslation<dim>::speed(double t) const {
  if (t < t0_ || t > t1_ || poly(c_, t) <= 0) return 0.0;
  return dpoly(c_, t);
}
template <int dim>
void PolynomialTranslation<dim>::state(double t, const Vec<dim>& x_ref, Vec<dim>& x, Vec<dim>& v) const {
  x = x_ref + displacement(t) * dir_;
  v = speed(t) * dir_;
}

template <int dim>
TabulatedTranslation<dim>::TabulatedTranslation(TimeSeries d, Vec<dim> direction)
    : d_(std::move(d)), dir_(direction.normalized()) {}

template <int dim> double TabulatedTranslation<dim>::speed(double t) const {
  const auto& ts = d_.t;
  if (ts.size() < 2 || t < ts.front() || t >= ts.back()) return 0.0;
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
  return (d_.y[i] - d_.y[i - 1]) / (ts[i] - ts[i - 1]);
}

template <int dim>
void TabulatedTranslation<dim>::state(double t, const Vec<dim>& x_ref, Vec<dim>& x, Vec<dim>& v) const {
  x = x_ref + displacement(t) * dir_;
  v = speed(t) * dir_;
}

template <int dim>
SinusoidalRotation<dim>::SinusoidalRotation(double theta0, double omega, Vec<dim> centre, Vec<3> axis)
    : theta0_(theta0), omega_(omega), centre_(centre), axis_(axis.normalized()) {}

template <int dim>
void SinusoidalRotation<dim>::state(double t, const Vec<dim>& x_ref, Vec<dim>& x, Vec<dim>& v) const {
  const double th = angle(t), w = angular_velocity(t);
  if constexpr (dim == 2) {
    const Vec<2> r = x_ref - centre_;
    const double c = std::cos(th), s = std::sin(th);
    const Vec<2> rr(c * r[0] - s * r[1], s * r[0] + c * r[1]);
    x = centre_ + rr;
    v = w * Vec<2>(-rr[1], rr[0]);  // omega e_z x r
  } else {
    const Vec<3> rr = Eigen::AngleAxisd(th, axis_) * (x_ref - centre_);
    x = centre_ + rr;
    v = w * axis_.cross(rr);
  }
}

template class PolynomialTranslation<2>;
template class PolynomialTranslation<3>;
template class TabulatedTranslation<2>;
template class TabulatedTranslation<3>;
template class SinusoidalRotation<2>;
template class SinusoidalRotation<3>;

}  // namespace mpsfem::mps
