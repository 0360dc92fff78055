#pragma once
// Progress of a run: a one-line bar with simulated time, steps/s and ETA on a terminal,
// plain periodic lines otherwise (logs, CI).
#include <chrono>
#include <string>

namespace mpsfem {

class Progress {
public:
  Progress(double t_end, std::string label);
  /// Called every step; prints at most a few times per second (terminal) or every 10 % (log).
  void update(double t, long step);
  void finish(double t, long step);
  /// A restarted run: rate and ETA count only the steps and time from (t0, step0) on.
  void resume_from(double t0, long step0) { t0_ = t0, step0_ = step0; }

private:
  void print(double t, long step, bool final);
  double t_end_;
  std::string label_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_;
  int last_decile_ = -1;
  double t0_ = 0;
  long step0_ = 0;
};

}  // namespace mpsfem
