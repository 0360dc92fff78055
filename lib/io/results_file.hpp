#pragma once
// results.h5: everything one run records, in a single HDF5 file that stays readable if the
// process is killed at any moment. Everything up to the last flush() is then intact.
//
// How: HDF5 1.10 single-writer/multiple-reader (SWMR) mode. SWMR orders the metadata writes
// so the file on disk is always a consistent snapshot; its price is that every group, dataset
// and attribute must exist before H5Fstart_swmr_write, after which datasets can only grow.
// Hence the two phases:
//   ResultsFile out("out/results.h5");
//   out.set_attribute("case", "dam_break");            // phase 1: declare everything
//   out.declare_probes({"p_gauge1", "tip_x"}, {"Pa", "m"});
//   out.declare_mesh("beam", nodes, cells, "Quadrilateral_9", {{"displacement", 2, "m"}, ...});
//   out.declare_particles("fluid", n, 2, {{"pressure", 1, "Pa"}, ...});
//   out.start();                                       // SWMR writing begins
//   out.append_probes(t, {...}); out.append_mesh_snapshot("beam", t, {u, ...}); ...
//   out.flush();                                       // phase 2: append, flush, repeat
//   out.close();                                       // (the destructor closes too)
// Beside the HDF5 file it keeps results.xdmf (for ParaView) and probes.csv, both rewritten at
// every flush so they never describe more than the HDF5 file holds. Layout: lib/io/README.md.
#include "io/csv_probe_writer.hpp"
#include "io/extendible_dataset.hpp"
#include "io/field_spec.hpp"
#include "io/hdf5_handle.hpp"
#include "io/xdmf_topology.hpp"
#include "io/xdmf_writer.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mpsfem::io {

using Connectivity = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Creates `dir` if needed and checks, before a run writes anything, that it is a writable
/// directory with at least `bytes_needed` available: InputError naming it (and, for the space, the
/// estimate against what is free) otherwise.
void prepare_output_directory(const std::filesystem::path& dir, std::uintmax_t bytes_needed = 0);

class ResultsFile {
public:
  struct Options {
    /// CSV copy of the probes; empty = none. Relative paths are taken beside the HDF5 file.
    std::filesystem::path probes_csv = "probes.csv";
    /// XDMF index; empty = none. Relative paths are taken beside the HDF5 file.
    std::filesystem::path xdmf = "results.xdmf";
  };

  /// Creates (truncates) the HDF5 file. Throws mpsfem::InputError if the directory does not
  /// exist or is not writable, std::runtime_error if HDF5 cannot create the file.
  explicit ResultsFile(std::filesystem::path h5_path) : ResultsFile(std::move(h5_path), Options{}) {}
  ResultsFile(std::filesystem::path h5_path, Options options);
  ~ResultsFile();  // close(), errors swallowed
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;

  // ---- phase 1 (before start(); std::logic_error afterwards) ----

  /// String attribute on the root group: resolved parameters (TOML/JSON text), code revision...
  void set_attribute(const std::string& name, const std::string& value);
  /// Scalar probe time series; `units` empty or one per name. No names: only /probes/time is kept.
  void declare_probes(const std::vector<std::string>& names, const std::vector<std::string>& units = {});
  /// A structure mesh. `nodes` is N x dim (dim 2 or 3), `cells` C x nodes_per_cell in gmsh
  /// node numbering when `gmsh_ordering` (converted to XDMF/VTK ordering on write), else
  /// already in XDMF ordering. Node indices are 0-based. Fields are nodal, N x components.
  /// A field named "displacement" with dim components makes the XDMF geometry the deformed
  /// positions (stored as /meshes/<name>/positions).
  void declare_mesh(const std::string& name, const Eigen::MatrixXd& nodes, const Connectivity& cells,
                    const std::string& xdmf_topology, const std::vector<FieldSpec>& fields,
                    bool gmsh_ordering = true);
  /// Same, with the connectivity flat (cells.size() must be a multiple of the topology's nodes per cell).
  void declare_mesh(const std::string& name, const Eigen::MatrixXd& nodes, const std::vector<int>& cells,
                    const std::string& xdmf_topology, const std::vector<FieldSpec>& fields,
                    bool gmsh_ordering = true);
  /// A particle set with a fixed number of particles; fields are per particle.
  void declare_particles(const std::string& name, long long count, int dim, const std::vector<FieldSpec>& fields);

  /// Ends phase 1: flushes the declarations and switches the file to SWMR writing.
  void start();

  // ---- phase 2 (after start(); std::logic_error before) ----
  // Sizes are checked (std::invalid_argument naming the entity/field).

  void append_probes(double t, const std::vector<double>& values);
  /// `fields` in declaration order, each N x components.
  void append_mesh_snapshot(const std::string& name, double t, const std::vector<Eigen::MatrixXd>& fields);
  /// `positions` count x dim; `fields` in declaration order, each count x components.
  void append_particles(const std::string& name, double t, const Eigen::MatrixXd& positions,
                        const std::vector<Eigen::MatrixXd>& fields);

  /// A restarted run: appends the records of `source` (the results.h5 of the run it continues) up
  /// to time t_end, so that this file holds the whole run. Returns the copied probe rows (time,
  /// values per probe). InputError naming `source` if it cannot be read or its shapes differ.
  struct ProbeRows {
    std::vector<double> t;
    std::vector<std::vector<double>> values;  // per row
  };
  ProbeRows copy_records_until(const std::filesystem::path& source, double t_end);

  /// Make everything appended so far durable against a kill: H5Fflush, then rewrite the XDMF
  /// (atomically) and flush the CSV.
  void flush();
  /// flush() and close the file; idempotent. Throws std::runtime_error if HDF5 fails.
  void close();

  const std::filesystem::path& path() const { return path_; }
  bool started() const { return started_; }

private:
  // One time-indexed group (/meshes/<name> or /particles/<name>).
  struct Series {
    std::string name, group_path;
    long long points = 0;
    int dim = 0;
    std::vector<FieldSpec> fields;
    std::vector<ExtendibleDataset> field_data;
    ExtendibleDataset time;
    std::vector<double> times;          // appended
    XdmfWriter::Entity xdmf;            // static part of the XDMF description
    // meshes: reference nodes padded to 3 columns, row-major, for the deformed positions
    std::vector<double> reference_xyz;
    int displacement_field = -1;
    std::optional<ExtendibleDataset> positions;
  };

  void require_phase(bool after_start, const char* call) const;
  void check_name(const std::string& kind, const std::string& name) const;
  Series& series(std::map<std::string, Series>& m, const std::string& kind, const std::string& name);
  void make_fields(Series& s, hid_t group);
  static std::vector<double> row_major(const Eigen::MatrixXd& m, int pad_to_cols = 0);
  void check_shape(const std::string& what, const Eigen::MatrixXd& m, long long rows, long long cols) const;

  std::filesystem::path path_, xdmf_path_, csv_path_;
  Hdf5Handle file_;
  bool started_ = false, closed_ = false;

  bool probes_declared_ = false;
  std::vector<std::string> probe_names_;
  std::optional<ExtendibleDataset> probe_time_, probe_values_;
  std::unique_ptr<CsvProbeWriter> csv_;

  std::map<std::string, Series> meshes_, particles_;
  std::vector<std::string> entity_order_;  // "m:<name>" / "p:<name>" in declaration order (XDMF blocks)
};

}  // namespace mpsfem::io
