#include "fem/gmsh_session.hpp"

#include <gmsh.h>
#include <omp.h>

namespace mpsfem::fem {

std::recursive_mutex& GmshSession::mutex() {
  // Never destroyed: sessions held by static caches finalize gmsh during static destruction.
  static auto* m = new std::recursive_mutex;
  return *m;
}

OmpThreadKeeper::OmpThreadKeeper(int inside) : threads_(omp_get_max_threads()) {
  if (inside > 0) omp_set_num_threads(inside);
}
OmpThreadKeeper::~OmpThreadKeeper() { omp_set_num_threads(threads_); }

GmshSession::GmshSession() {
  const OmpThreadKeeper keep;
  // No command-line arguments and no user config files: a run must not depend on ~/.gmshrc.
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
}

GmshSession::~GmshSession() {
  std::lock_guard lock(mutex());
  const OmpThreadKeeper keep;
  gmsh::finalize();
}

GmshSession::Handle GmshSession::acquire(bool verbose) {
  std::lock_guard lock(mutex());
  static std::weak_ptr<GmshSession> live;
  Handle h = live.lock();
  if (!h) {
    h = Handle(new GmshSession());
    live = h;
  }
  if (verbose) gmsh::option::setNumber("General.Terminal", 1);
  return h;
}

}  // namespace mpsfem::fem
