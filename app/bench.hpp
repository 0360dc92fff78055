#pragma once
// `mpsfem bench`: throughput of the real pipeline on a case (default: the dam break), over
// particle spacings, thread counts and Laplacian radii. A benchmark that prints figures, not a test.
// On a coupled case (a structure and a sub-iterated coupling, e.g. `bench cases/antoci_gate
// --tier ci --dp case --radius-laplacian case`) it also reports the fluid solves per step
// (sub-iterations), PPE and Newton iterations. Beside the runs it measures a STREAM-style triad
// on the same machine and sets the PPE solve's fine-level matrix traffic against it.
#include <string>
#include <vector>

namespace mpsfem::app {

struct BenchOptions {
  std::string case_arg = "cases/dam_break";
  std::vector<std::string> spacings = {"5 mm", "2.5 mm", "1.25 mm"};
  std::vector<int> threads = {1, 2};
  std::vector<std::string> laplacian_radii = {"4.01", "3.1"};  ///< "case": the case's own value (also for spacings)
  std::string tier;  ///< the case's tier ("" the base)
  long steps = 50, warmup = 10;
  std::vector<std::string> overrides;
};

/// Runs every combination in a child process (so that peak memory is per run), prints a Markdown
/// table (particle-steps/s, ms per step per stage, PPE iterations, peak memory). Returns 0, or 1 if
/// a run failed.
int bench(const BenchOptions& options);

}  // namespace mpsfem::app
