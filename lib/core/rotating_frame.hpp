#pragma once
// A non-inertial frame that rolls about a fixed axis: the frame of a rolling tank (paper §4.4,
// eq. 38). A scene solved in it keeps its walls and clamps at rest and adds, to every material
// point, the frame's apparent body force per unit mass
//
//   b(x, v, t) = R(t)^T g  -  alpha x r  -  omega x (omega x r)  -  2 omega x v,   r = x - c,
//
// (gravity seen from the tilted frame, then the Euler, centrifugal and Coriolis terms), with x and
// v the point's position and velocity in the frame. The rotation lies in the plane of the first
// axis and the vertical (the last axis): in 2D the x-y plane, counter-clockwise positive; in 3D the
// x-z plane (a roll about the y axis), x towards z positive.
#include <memory>

#include "core/time_series.hpp"
#include "core/vec.hpp"

namespace mpsfem {

/// theta(t) [rad] and its first two derivatives.
struct RollState {
  double angle = 0, rate = 0, acceleration = 0;  // [rad], [rad/s], [rad/s^2]
};

class RollLaw {
public:
  virtual ~RollLaw() = default;
  virtual RollState at(double t) const = 0;
};

/// theta(t) = theta0 sin(omega t) (eq. 38).
class SineRoll final : public RollLaw {
public:
  SineRoll(double theta0, double omega) : theta0_(theta0), omega_(omega) {}
  RollState at(double t) const override;

private:
  double theta0_, omega_;  // [rad], [rad/s]
};

/// theta(t) = theta0 (1 - cos(omega t)) / 2: from rest (angle and rate 0 at t = 0) to theta0 at
/// t = pi / omega. A tank tilted slowly and smoothly (the equilibrium test of a rolling frame).
class RaisedCosineRoll final : public RollLaw {
public:
  RaisedCosineRoll(double theta0, double omega) : theta0_(theta0), omega_(omega) {}
  RollState at(double t) const override;

private:
  double theta0_, omega_;
};

/// A measured roll history theta(t_k) [rad]: theta piecewise linear between the samples; the
/// rate and the acceleration are the central differences at the samples, interpolated linearly
/// between them (so the fictitious forces are continuous in time); held at rest outside the table.
class TabulatedRoll final : public RollLaw {
public:
  explicit TabulatedRoll(TimeSeries theta);
  RollState at(double t) const override;

private:
  TimeSeries theta_, rate_, acceleration_;
};

template <int dim> class RotatingFrame {
public:
  /// `gravity`: the world's [m/s^2]; `centre`: the fixed point of the rotation [m].
  RotatingFrame(std::shared_ptr<const RollLaw> law, const Vec<dim>& centre, const Vec<dim>& gravity)
      : law_(std::move(law)), centre_(centre), gravity_(gravity) {}

  RollState roll(double t) const { return law_->at(t); }
  const Vec<dim>& centre() const { return centre_; }
  /// The apparent body force per unit mass b(x, v, t) above; without_gravity drops R^T g (for a
  /// body whose self weight the scene leaves out).
  Vec<dim> body_acceleration(const Vec<dim>& x, const Vec<dim>& v, double t, bool with_gravity = true) const;
  /// The same at several points at one time (evaluates the law once).
  Vec<dim> body_acceleration(const RollState& s, const Vec<dim>& x, const Vec<dim>& v, bool with_gravity = true) const;
  /// A frame point's world position and a world point's frame position at time t.
  Vec<dim> to_world(const Vec<dim>& x, double t) const;
  Vec<dim> to_frame(const Vec<dim>& x_world, double t) const;

private:
  Vec<dim> rotated(const Vec<dim>& x, double angle) const;

  std::shared_ptr<const RollLaw> law_;
  Vec<dim> centre_, gravity_;
};

}  // namespace mpsfem
