#include "bench.hpp"

#include <omp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "core/case_file.hpp"
#include "core/error.hpp"
#include "scene/simulation.hpp"

namespace fs = std::filesystem;

namespace mpsfem::app {
namespace {

struct Sample {
  std::string spacing, radius;
  int threads = 0;
  long particles = 0, steps = 0, fluid_solves = 0, ppe_iterations = 0, newton_iterations = 0;
  long ppe_rows = 0, ppe_nonzeros = 0;
  double wall = 0, memory = 0;
  std::vector<std::pair<std::string, double>> stages;  // seconds
  std::string failure;
};

// Child side: one run, its figures written to `fd` as key=value lines.
void run_child(const BenchOptions& o, const std::string& spacing, const std::string& radius, int threads, int fd) {
  std::ostringstream out;
  try {
    omp_set_num_threads(threads);
    fs::path file = fs::is_directory(o.case_arg) ? fs::path(o.case_arg) / "case.toml" : fs::path(o.case_arg);
    auto sets = o.overrides;
    if (spacing != "case") sets.push_back("fluid.particle_spacing=\"" + spacing + "\"");
    if (radius != "case") sets.push_back("fluid.radius_laplacian=" + radius);
    auto cf = CaseFile::load(file, o.tier, sets);
    auto sim = scene::build(*cf);
    cf->root().skip("validation");
    cf->check_all_read();
    scene::RunOptions ro;
    ro.out_dir = fs::temp_directory_path() / ("mpsfem_bench_" + std::to_string(getpid()));
    ro.progress = false;
    ro.max_steps = o.warmup + o.steps;
    ro.warmup_steps = o.warmup;
    ro.checkpoint_at_max_steps = false;
    ro.parameters_toml = cf->resolved_toml();
    const auto r = sim->run(ro);
    fs::remove_all(ro.out_dir);
    out << "particles=" << r.size.fluid_particles << "\nsteps=" << r.steps << "\nwall=" << r.wall_time_s
        << "\nsolves=" << r.fluid_solves << "\nppe=" << r.ppe_iterations << "\nnewton=" << r.newton_iterations
        << "\nrows=" << r.ppe_rows << "\nnonzeros=" << r.ppe_nonzeros << "\nmemory=" << r.peak_memory_mib << "\n";
    for (const auto& s : r.stages) out << "stage=" << s.name << "\t" << s.seconds << "\n";
    if (r.failed) out << "failure=" << r.failure << "\n";
  } catch (const std::exception& e) {
    out << "failure=" << e.what() << "\n";
  }
  const std::string text = out.str();
  if (write(fd, text.data(), text.size()) < 0) std::perror("bench");
}

Sample run_one(const BenchOptions& o, const std::string& spacing, const std::string& radius, int threads) {
  Sample s;
  s.spacing = spacing, s.radius = radius, s.threads = threads;
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("bench: pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    run_child(o, spacing, radius, threads, fds[1]);
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) text.append(buf, n);
  close(fds[0]);
  waitpid(pid, nullptr, 0);
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    const std::string k = line.substr(0, eq), v = line.substr(eq + 1);
    if (k == "particles") s.particles = std::stol(v);
    else if (k == "steps") s.steps = std::stol(v);
    else if (k == "wall") s.wall = std::stod(v);
    else if (k == "ppe") s.ppe_iterations = std::stol(v);
    else if (k == "solves") s.fluid_solves = std::stol(v);
    else if (k == "newton") s.newton_iterations = std::stol(v);
    else if (k == "rows") s.ppe_rows = std::stol(v);
    else if (k == "nonzeros") s.ppe_nonzeros = std::stol(v);
    else if (k == "memory") s.memory = std::stod(v);
    else if (k == "failure") s.failure = v;
    else if (k == "stage") {
      const auto tab = v.find('\t');
      s.stages.emplace_back(v.substr(0, tab), std::stod(v.substr(tab + 1)));
    }
  }
  if (text.empty()) s.failure = "the benchmark process died";
  return s;
}

// STREAM's triad a = b + s c (McCalpin), arrays far beyond the caches; the best of 5 passes, in
// GB/s counting 24 bytes per element (two reads, one write; the write-allocate read is not counted,
// as in STREAM).
double triad_gb_per_s(int threads) {
  const std::size_t n = 20'000'000;  // 3 x 160 MB
  std::vector<double> a(n), b(n), c(n);
  omp_set_num_threads(threads);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) a[i] = 0, b[i] = 1, c[i] = 2;  // first touch by the same threads
  double best = 1e300;
  for (int pass = 0; pass < 5; ++pass) {
    const double t0 = omp_get_wtime();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
    best = std::min(best, omp_get_wtime() - t0);
  }
  if (a[n / 2] != 7.0) throw std::logic_error("bench: triad gave a wrong value");
  return 24.0 * n / best / 1e9;
}

// A lower bound of the PPE solve's memory traffic per PCG iteration: four passes over the fine
// level's matrix (PCG's product, the V-cycle's down and up Gauss-Seidel sweeps, its residual),
// 12 bytes per nonzero (value, column) and 8 per row; the coarse levels and the vectors are left out.
double ppe_bytes_per_iteration(const Sample& s) { return 4.0 * (12.0 * s.ppe_nonzeros + 8.0 * s.ppe_rows); }

}  // namespace

int bench(const BenchOptions& o) {
  std::vector<Sample> samples;
  std::vector<std::string> columns;
  int failures = 0;
  for (const auto& radius : o.laplacian_radii)
    for (const auto& dp : o.spacings)
      for (int th : o.threads) {
        std::cerr << "bench: dp = " << dp << ", r_lap = " << radius << " dp, " << th << " thread(s) ..." << std::endl;
        samples.push_back(run_one(o, dp, radius, th));
        for (const auto& [name, sec] : samples.back().stages) {
          bool seen = false;
          for (const auto& c : columns) seen = seen || c == name;
          if (!seen) columns.push_back(name);
        }
        failures += !samples.back().failure.empty();
      }
  std::ostringstream t;
  t << std::fixed;
  bool coupled = false;
  for (const auto& s : samples) coupled = coupled || s.fluid_solves > s.steps;
  t << "\n| dp | r_lap/dp | threads | fluid particles | particle-steps/s | ms/step |";
  if (coupled) t << " fluid solves/step | particle-solves/s | Newton iterations/step |";
  for (const auto& c : columns) t << " " << c << " [ms/step] |";
  t << " PPE iterations/solve | PPE solve >= GB/s | peak memory [MiB] |\n|---|---|---|---|---|---|";
  if (coupled) t << "---|---|---|";
  for (std::size_t k = 0; k < columns.size(); ++k) t << "---|";
  t << "---|---|---|\n";
  for (const auto& s : samples) {
    if (!s.failure.empty()) {
      t << "| " << s.spacing << " | " << s.radius << " | " << s.threads << " | failed: " << s.failure << " |\n";
      continue;
    }
    const double per_step = s.steps ? 1e3 * s.wall / s.steps : 0;
    t << "| " << s.spacing << " | " << s.radius << " | " << s.threads << " | " << s.particles << " | "
      << std::setprecision(0) << (s.wall > 0 ? s.particles * s.steps / s.wall : 0) << " | " << std::setprecision(2)
      << per_step << " |";
    if (coupled)
      t << " " << std::setprecision(2) << (s.steps ? double(s.fluid_solves) / s.steps : 0) << " | "
        << std::setprecision(0) << (s.wall > 0 ? s.particles * s.fluid_solves / s.wall : 0) << " | "
        << std::setprecision(2) << (s.steps ? double(s.newton_iterations) / s.steps : 0) << " |";
    double ppe_seconds = 0;
    for (const auto& c : columns) {
      double v = 0;
      for (const auto& [name, sec] : s.stages)
        if (name == c) v = sec;
      if (c == "fluid: PPE solve") ppe_seconds = v;
      t << " " << std::setprecision(2) << (s.steps ? 1e3 * v / s.steps : 0) << " |";
    }
    t << " " << std::setprecision(1) << (s.fluid_solves ? double(s.ppe_iterations) / s.fluid_solves : 0) << " | "
      << std::setprecision(2) << (ppe_seconds > 0 ? ppe_bytes_per_iteration(s) * s.ppe_iterations / ppe_seconds / 1e9 : 0)
      << " | " << std::setprecision(0) << s.memory << " |\n";
  }
  std::cout << "# mpsfem bench: " << o.case_arg << (o.tier.empty() ? "" : " (tier " + o.tier + ")") << ", " << o.steps
            << " steps after " << o.warmup << " warm-up steps\n"
            << t.str();
  std::cout << std::fixed << "\nMemory bandwidth on this machine, STREAM-style triad (24 B per element):";
  for (int th : o.threads) std::cout << " " << std::setprecision(1) << triad_gb_per_s(th) << " GB/s on " << th << " thread(s);";
  std::cout << "\n'PPE solve >= GB/s': four passes over the fine-level matrix per PCG iteration (12 B per nonzero, "
               "8 B per row), coarse levels and vectors left out: a lower bound of the solve's traffic.\n";
  return failures ? 1 : 0;
}

}  // namespace mpsfem::app
