#pragma once
// One process-wide gmsh session shared by everything that talks to gmsh.
//
// gmsh has one global state: initialize() once, finalize() once, and its API is not thread-safe.
// Holders of a GmshSession::Handle keep gmsh alive; the last one to go finalizes it. Every call
// into gmsh goes under lock() so that OpenMP loops calling, e.g., shape-function evaluation stay safe.
#include <memory>
#include <mutex>

namespace mpsfem::fem {

/// Keeps the OpenMP thread count across calls into gmsh. gmsh's General.NumThreads defaults to 1
/// and gmsh::initialize (and meshing) apply it with omp_set_num_threads, which silently made every
/// run with a structure single-threaded; the keeper restores the count the caller had. With
/// `inside` > 0 it sets that count for its scope: meshing runs with 1, because gmsh 4.8's threaded
/// 1D meshing (GEdge::mesh in an OpenMP region) aborts now and then (seen in ~1 of 50-100 runs).
class OmpThreadKeeper {
public:
  explicit OmpThreadKeeper(int inside = 0);
  ~OmpThreadKeeper();
  OmpThreadKeeper(const OmpThreadKeeper&) = delete;
  OmpThreadKeeper& operator=(const OmpThreadKeeper&) = delete;

private:
  int threads_;
};

class GmshSession {
public:
  using Handle = std::shared_ptr<GmshSession>;

  /// Returns the live session, initializing gmsh if nobody holds it. verbose=false keeps gmsh
  /// quiet (General.Terminal = 0); a later verbose request turns the terminal on.
  static Handle acquire(bool verbose = false);

  /// The mutex that serializes all calls into gmsh (gmsh's API is not re-entrant).
  static std::recursive_mutex& mutex();

  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

private:
  GmshSession();
};

}  // namespace mpsfem::fem
