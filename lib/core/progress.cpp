#include "core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace mpsfem {

Progress::Progress(double t_end, std::string label)
    : t_end_(t_end), label_(std::move(label)), terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(double t, long step) {
  const auto now = std::chrono::steady_clock::now();
  if (terminal_) {
    if (std::chrono::duration<double>(now - last_).count() < 0.25) return;
    last_ = now;
    print(t, step, false);
  } else {
    const int decile = static_cast<int>(10.0 * t / t_end_);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    print(t, step, false);
  }
}

void Progress::finish(double t, long step) { print(t, step, true); }

void Progress::print(double t, long step, bool final) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = t_end_ > 0 ? t / t_end_ : 1.0;
  const double rate = wall > 0 ? (step - step0_) / wall : 0.0;
  const double done = t_end_ > t0_ ? (t - t0_) / (t_end_ - t0_) : 1.0;  // of this part of the run
  const double eta = done > 0 ? wall * (1.0 - done) / done : 0.0;
  if (terminal_) {
    const int width = 30;
    const int filled = static_cast<int>(frac * width + 0.5);
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] t = %.4g / %.4g s  %6.0f steps/s  ETA %5.1f s ", label_.c_str(), bar.c_str(), t,
                 t_end_, rate, eta);
    if (final) std::fprintf(stderr, "\n");
  } else {
    std::fprintf(stderr, "%s: t = %.4g / %.4g s (%3.0f %%), %ld steps, %.0f steps/s, wall %.1f s, ETA %.1f s\n",
                 label_.c_str(), t, t_end_, 100.0 * frac, step, rate, wall, eta);
  }
  std::fflush(stderr);
}

}  // namespace mpsfem
