#pragma once
// Averages interface loads over a window of k fluid steps, for a structure sub-cycled at k times
// the fluid step: add() after every fluid step, take() when full() (before the structure step).
#include <Eigen/Core>

#include "core/state_archive.hpp"

namespace mpsfem::coupling {

class LoadWindow {
public:
  /// steps >= 1 (1: no averaging). Throws std::invalid_argument otherwise.
  explicit LoadWindow(int steps);
  void add(const Eigen::VectorXd& nodal);
  int steps() const { return steps_; }
  int count() const { return count_; }
  bool full() const { return count_ >= steps_; }
  /// Mean of the loads added since the last take() (count() >= 1, else std::logic_error).
  Eigen::VectorXd average() const;
  /// average(), then starts a new window.
  Eigen::VectorXd take();
  /// The open window (count and sum), for a restarted run.
  void archive(StateArchive& a) {
    a.value("count", count_);
    a.vector("sum", sum_);
  }

private:
  int steps_;
  int count_ = 0;
  Eigen::VectorXd sum_;
};

}  // namespace mpsfem::coupling
