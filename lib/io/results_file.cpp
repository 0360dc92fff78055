#include "io/results_file.hpp"

#include "core/error.hpp"
#include "io/hdf5_error.hpp"
#include "io/hdf5_objects.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mpsfem::io {

namespace fs = std::filesystem;

namespace {
fs::path beside(const fs::path& h5, const fs::path& p) {
  if (p.empty() || p.is_absolute()) return p;
  return h5.parent_path() / p;
}
}  // namespace

void prepare_output_directory(const fs::path& dir, std::uintmax_t bytes_needed) {
  // Checked on the nearest folder that exists, so that a refused run creates nothing.
  std::error_code ec;
  fs::path existing = fs::absolute(dir, ec);
  while (!existing.empty() && !fs::exists(existing, ec) && existing != existing.parent_path()) existing = existing.parent_path();
  if (!fs::is_directory(existing, ec))
    throw InputError(dir.string(), "", "cannot create the output directory: '" + existing.string() + "' is not a directory");
  // access() says yes to root on any directory; a file created and removed again says what a run can do
  const fs::path probe = existing / (".mpsfem_write_test_" + std::to_string(::getpid()));
  std::FILE* f = ::access(existing.c_str(), W_OK) == 0 ? std::fopen(probe.c_str(), "w") : nullptr;
  if (!f) throw InputError(dir.string(), "", "cannot create or write the output directory: '" + existing.string() + "' is not writable");
  std::fclose(f);
  fs::remove(probe, ec);
  const auto space = fs::space(existing, ec);
  if (!ec && bytes_needed > 0 && space.available < bytes_needed) {
    auto gb = [](std::uintmax_t b) {
      std::ostringstream os;
      os.precision(3);
      os << static_cast<double>(b) / 1e9 << " GB";
      return os.str();
    };
    throw InputError(dir.string(), "", "the run needs about " + gb(bytes_needed) + " (results and checkpoints), the disk has " +
                                           gb(space.available) + " free: free space, choose another --out, or write "
                                           "fewer snapshots (time.output_interval)");
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(dir.string(), "", "cannot create the output directory: " + (ec ? ec.message() : "not a directory"));
}

ResultsFile::ResultsFile(fs::path h5_path, Options options) : path_(std::move(h5_path)) {
  Hdf5Error::silence();
  // A bad output directory is an input problem (the case file names it), not an I/O failure.
  const fs::path dir = path_.parent_path().empty() ? fs::path(".") : path_.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(path_.string(), "", "output directory '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw InputError(path_.string(), "", "output directory '" + dir.string() + "' is not writable");
  xdmf_path_ = beside(path_, options.xdmf);
  csv_path_ = beside(path_, options.probes_csv);

  const std::string f = path_.string();
  // SWMR needs the 1.10 file format (superblock v3, extensible-array chunk indexes).
  Hdf5Handle fapl{Hdf5Error::check(H5Pcreate(H5P_FILE_ACCESS), f, "H5Pcreate"), H5Pclose};
  Hdf5Error::check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), f,
                   "cannot request the HDF5 1.10 file format");
  file_ = Hdf5Handle{Hdf5Error::check(H5Fcreate(f.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), f,
                                      "cannot create HDF5 file"),
                     H5Fclose};
  Hdf5Objects obj(f);
  obj.write_string_attribute(file_.get(), "format", "mpsfem-results");
  obj.write_int_attribute(file_.get(), "format_version", 1);
}

ResultsFile::~ResultsFile() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; whatever was flushed before is intact on disk.
  }
}

void ResultsFile::require_phase(bool after_start, const char* call) const {
  if (closed_) throw std::logic_error(path_.string() + ": " + call + " after close()");
  if (after_start && !started_) throw std::logic_error(path_.string() + ": " + call + " before start()");
  if (!after_start && started_)
    throw std::logic_error(path_.string() + ": " + call +
                           " after start(): HDF5 SWMR cannot create objects once writing has started");
}

void ResultsFile::check_name(const std::string& kind, const std::string& name) const {
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    throw std::invalid_argument(path_.string() + ": invalid " + kind + " name '" + name + "'");
  if (meshes_.count(name) || particles_.count(name))
    throw std::invalid_argument(path_.string() + ": " + kind + " '" + name + "' already declared");
}

ResultsFile::Series& ResultsFile::series(std::map<std::string, Series>& m, const std::string& kind,
                                         const std::string& name) {
  auto it = m.find(name);
  if (it == m.end()) throw std::invalid_argument(path_.string() + ": no " + kind + " '" + name + "' declared");
  return it->second;
}

void ResultsFile::set_attribute(const std::string& name, const std::string& value) {
  require_phase(false, "set_attribute");
  Hdf5Objects(path_.string()).write_string_attribute(file_.get(), name, value);
}

void ResultsFile::declare_probes(const std::vector<std::string>& names, const std::vector<std::string>& units) {
  require_phase(false, "declare_probes");
  const std::string f = path_.string();
  if (probes_declared_) throw std::logic_error(f + ": declare_probes called twice");
  if (!units.empty() && units.size() != names.size())
    throw std::invalid_argument(f + ": declare_probes: " + std::to_string(units.size()) + " units for " +
                                std::to_string(names.size()) + " probes");
  if (std::set<std::string>(names.begin(), names.end()).size() != names.size())
    throw std::invalid_argument(f + ": declare_probes: duplicate probe name");
  Hdf5Objects obj(f);
  Hdf5Handle g = obj.create_group(file_.get(), "probes");
  probe_time_.emplace(g.get(), "time", std::vector<hsize_t>{}, f);
  obj.write_string_attribute(probe_time_->id(), "unit", "s");
  // No probes (a scene may have none): only the times are kept; HDF5 has no zero-width chunks.
  if (!names.empty()) {
    probe_values_.emplace(g.get(), "values", std::vector<hsize_t>{names.size()}, f);
    obj.write_string_array_attribute(probe_values_->id(), "names", names);
    obj.write_string_array_attribute(probe_values_->id(), "units",
                                     units.empty() ? std::vector<std::string>(names.size(), "") : units);
  }
  probe_names_ = names;
  probes_declared_ = true;
  if (!csv_path_.empty()) csv_ = std::make_unique<CsvProbeWriter>(csv_path_, names);
}

void ResultsFile::make_fields(Series& s, hid_t group) {
  const std::string f = path_.string();
  Hdf5Objects obj(f);
  std::set<std::string> seen;
  for (const auto& spec : s.fields) {
    if (spec.name.empty() || spec.name.find('/') != std::string::npos || !seen.insert(spec.name).second)
      throw std::invalid_argument(f + ": " + s.name + ": invalid or duplicate field name '" + spec.name + "'");
    if (spec.components < 1)
      throw std::invalid_argument(f + ": " + s.name + ": field '" + spec.name + "' needs >= 1 component");
  }
  s.time = ExtendibleDataset(group, "time", {}, f);
  obj.write_string_attribute(s.time.id(), "unit", "s");
  Hdf5Handle fg = obj.create_group(group, "fields");
  for (const auto& spec : s.fields) {
    s.field_data.emplace_back(fg.get(), spec.name, std::vector<hsize_t>{hsize_t(s.points), hsize_t(spec.components)},
                              f);
    obj.write_string_attribute(s.field_data.back().id(), "unit", spec.unit);
    obj.write_int_attribute(s.field_data.back().id(), "components", spec.components);
    s.xdmf.fields.push_back(spec);
    s.xdmf.field_paths.push_back(s.group_path + "/fields/" + spec.name);
  }
}

std::vector<double> ResultsFile::row_major(const Eigen::MatrixXd& m, int pad_to_cols) {
  const Eigen::Index cols = std::max<Eigen::Index>(m.cols(), pad_to_cols);
  std::vector<double> r(std::size_t(m.rows() * cols), 0.0);
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) r[std::size_t(i * cols + j)] = m(i, j);
  return r;
}

void ResultsFile::declare_mesh(const std::string& name, const Eigen::MatrixXd& nodes, const std::vector<int>& cells,
                               const std::string& xdmf_topology, const std::vector<FieldSpec>& fields,
                               bool gmsh_ordering) {
  const int npc = XdmfTopology::lookup(xdmf_topology).nodes_per_cell;
  if (cells.size() % std::size_t(npc) != 0)
    throw std::invalid_argument(path_.string() + ": mesh '" + name + "': " + std::to_string(cells.size()) +
                                " connectivity entries is not a multiple of " + std::to_string(npc) + " (" +
                                xdmf_topology + ")");
  Connectivity c = Eigen::Map<const Connectivity>(cells.data(), Eigen::Index(cells.size() / npc), npc);
  declare_mesh(name, nodes, c, xdmf_topology, fields, gmsh_ordering);
}

void ResultsFile::declare_mesh(const std::string& name, const Eigen::MatrixXd& nodes, const Connectivity& cells,
                               const std::string& xdmf_topology, const std::vector<FieldSpec>& fields,
                               bool gmsh_ordering) {
  require_phase(false, "declare_mesh");
  check_name("mesh", name);
  const std::string f = path_.string(), where = f + ": mesh '" + name + "': ";
  const XdmfTopology& topo = XdmfTopology::lookup(xdmf_topology);
  const int dim = int(nodes.cols());
  if (dim != 2 && dim != 3) throw std::invalid_argument(where + "nodes must have 2 or 3 columns");
  if (nodes.rows() == 0 || cells.rows() == 0) throw std::invalid_argument(where + "no nodes or no cells");
  if (cells.cols() != topo.nodes_per_cell)
    throw std::invalid_argument(where + xdmf_topology + " has " + std::to_string(topo.nodes_per_cell) +
                                " nodes per cell, connectivity has " + std::to_string(cells.cols()));
  if (cells.minCoeff() < 0 || cells.maxCoeff() >= nodes.rows())
    throw std::invalid_argument(where + "connectivity refers to a node outside 0.." +
                                std::to_string(nodes.rows() - 1));

  Connectivity xc = cells;
  if (gmsh_ordering && !topo.from_gmsh.empty())
    for (Eigen::Index e = 0; e < cells.rows(); ++e)
      for (int i = 0; i < topo.nodes_per_cell; ++i) xc(e, i) = cells(e, topo.from_gmsh[std::size_t(i)]);

  Hdf5Objects obj(f);
  if (meshes_.empty()) obj.create_group(file_.get(), "meshes");
  Series s;
  s.name = name;
  s.group_path = "/meshes/" + name;
  s.points = nodes.rows();
  s.dim = dim;
  s.fields = fields;
  Hdf5Handle g = obj.create_group(file_.get(), s.group_path);
  obj.write_int_attribute(g.get(), "dim", dim);
  s.reference_xyz = row_major(nodes, 3);
  Hdf5Handle nds = obj.write_dataset(g.get(), "nodes", {hsize_t(s.points), 3}, H5T_NATIVE_DOUBLE,
                                     s.reference_xyz.data());
  obj.write_string_attribute(nds.get(), "unit", "m");
  Hdf5Handle cds = obj.write_dataset(g.get(), "cells", {hsize_t(xc.rows()), hsize_t(xc.cols())}, H5T_NATIVE_INT,
                                     xc.data());
  obj.write_string_attribute(cds.get(), "xdmf_topology", xdmf_topology);
  obj.write_string_attribute(cds.get(), "node_ordering", "xdmf (= VTK)");
  make_fields(s, g.get());
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == "displacement" && fields[i].components == dim) s.displacement_field = int(i);
  if (s.displacement_field >= 0) {
    // Deformed positions as their own dataset: a plain XYZ geometry is what every ParaView
    // version reads; an XDMF Function adding the (2-column in 2D) displacement is not.
    s.positions.emplace(g.get(), "positions", std::vector<hsize_t>{hsize_t(s.points), 3}, f);
    obj.write_string_attribute(s.positions->id(), "unit", "m");
  }

  s.xdmf.name = name;
  s.xdmf.topology_type = xdmf_topology;
  s.xdmf.nodes_per_cell = topo.nodes_per_cell;
  s.xdmf.cells = xc.rows();
  s.xdmf.points = s.points;
  s.xdmf.topology_path = s.group_path + "/cells";
  s.xdmf.geometry_per_snapshot = s.positions.has_value();
  s.xdmf.geometry_path = s.group_path + (s.positions ? "/positions" : "/nodes");
  meshes_.emplace(name, std::move(s));
  entity_order_.push_back("m:" + name);
}

void ResultsFile::declare_particles(const std::string& name, long long count, int dim,
                                    const std::vector<FieldSpec>& fields) {
  require_phase(false, "declare_particles");
  check_name("particle set", name);
  const std::string f = path_.string(), where = f + ": particle set '" + name + "': ";
  if (dim != 2 && dim != 3) throw std::invalid_argument(where + "dim must be 2 or 3");
  if (count < 1) throw std::invalid_argument(where + "count must be positive");
  Hdf5Objects obj(f);
  if (particles_.empty()) obj.create_group(file_.get(), "particles");
  Series s;
  s.name = name;
  s.group_path = "/particles/" + name;
  s.points = count;
  s.dim = dim;
  s.fields = fields;
  Hdf5Handle g = obj.create_group(file_.get(), s.group_path);
  obj.write_int_attribute(g.get(), "dim", dim);
  obj.write_int_attribute(g.get(), "count", count);
  std::vector<int> conn(static_cast<std::size_t>(count));
  std::iota(conn.begin(), conn.end(), 0);
  obj.write_dataset(g.get(), "connectivity", {hsize_t(count), 1}, H5T_NATIVE_INT, conn.data());
  s.positions.emplace(g.get(), "positions", std::vector<hsize_t>{hsize_t(count), 3}, f);
  obj.write_string_attribute(s.positions->id(), "unit", "m");
  make_fields(s, g.get());

  s.xdmf.name = name;
  s.xdmf.topology_type = "Polyvertex";
  s.xdmf.nodes_per_cell = 1;
  s.xdmf.cells = count;
  s.xdmf.points = count;
  s.xdmf.topology_path = s.group_path + "/connectivity";
  s.xdmf.geometry_per_snapshot = true;
  s.xdmf.geometry_path = s.group_path + "/positions";
  particles_.emplace(name, std::move(s));
  entity_order_.push_back("p:" + name);
}

void ResultsFile::start() {
  require_phase(false, "start");
  const std::string f = path_.string();
  Hdf5Error::check(H5Fflush(file_.get(), H5F_SCOPE_GLOBAL), f, "cannot flush declarations");
  Hdf5Error::check(H5Fstart_swmr_write(file_.get()), f, "cannot start SWMR writing");
  started_ = true;
  flush();  // an (empty) XDMF exists from the start
}

void ResultsFile::check_shape(const std::string& what, const Eigen::MatrixXd& m, long long rows,
                              long long cols) const {
  if (m.rows() != rows || m.cols() != cols)
    throw std::invalid_argument(path_.string() + ": " + what + " is " + std::to_string(m.rows()) + " x " +
                                std::to_string(m.cols()) + ", expected " + std::to_string(rows) + " x " +
                                std::to_string(cols));
}

void ResultsFile::append_probes(double t, const std::vector<double>& values) {
  require_phase(true, "append_probes");
  if (!probes_declared_) throw std::logic_error(path_.string() + ": append_probes without declare_probes");
  if (values.size() != probe_names_.size())
    throw std::invalid_argument(path_.string() + ": " + std::to_string(values.size()) + " probe values given, " +
                                std::to_string(probe_names_.size()) + " probes declared");
  // Data before time: a reader that trusts len(time) never reads an unwritten record.
  if (probe_values_) probe_values_->append(values.data());
  probe_time_->append(&t);
  if (csv_) csv_->append(t, values);
}

void ResultsFile::append_mesh_snapshot(const std::string& name, double t, const std::vector<Eigen::MatrixXd>& fields) {
  require_phase(true, "append_mesh_snapshot");
  Series& s = series(meshes_, "mesh", name);
  if (fields.size() != s.fields.size())
    throw std::invalid_argument(path_.string() + ": mesh '" + name + "': " + std::to_string(fields.size()) +
                                " fields given, " + std::to_string(s.fields.size()) + " declared");
  for (std::size_t i = 0; i < fields.size(); ++i)
    check_shape("mesh '" + name + "' field '" + s.fields[i].name + "'", fields[i], s.points, s.fields[i].components);
  for (std::size_t i = 0; i < fields.size(); ++i) s.field_data[i].append(row_major(fields[i]).data());
  if (s.positions) {
    std::vector<double> xyz = s.reference_xyz;
    const Eigen::MatrixXd& u = fields[std::size_t(s.displacement_field)];
    for (Eigen::Index n = 0; n < u.rows(); ++n)
      for (Eigen::Index d = 0; d < u.cols(); ++d) xyz[std::size_t(n * 3 + d)] += u(n, d);
    s.positions->append(xyz.data());
  }
  s.time.append(&t);
  s.times.push_back(t);
}

void ResultsFile::append_particles(const std::string& name, double t, const Eigen::MatrixXd& positions,
                                   const std::vector<Eigen::MatrixXd>& fields) {
  require_phase(true, "append_particles");
  Series& s = series(particles_, "particle set", name);
  check_shape("particle set '" + name + "' positions", positions, s.points, s.dim);
  if (fields.size() != s.fields.size())
    throw std::invalid_argument(path_.string() + ": particle set '" + name + "': " + std::to_string(fields.size()) +
                                " fields given, " + std::to_string(s.fields.size()) + " declared");
  for (std::size_t i = 0; i < fields.size(); ++i)
    check_shape("particle set '" + name + "' field '" + s.fields[i].name + "'", fields[i], s.points,
                s.fields[i].components);
  s.positions->append(row_major(positions, 3).data());
  for (std::size_t i = 0; i < fields.size(); ++i) s.field_data[i].append(row_major(fields[i]).data());
  s.time.append(&t);
  s.times.push_back(t);
}

namespace {
// Reads dataset `path` of `file` as records along its first dimension.
class RecordReader {
public:
  RecordReader(hid_t file, const std::string& path, const std::string& name) : name_(name), path_(path) {
    if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0)
      throw InputError(name_, path, "missing from the results of the run to continue");
    ds_ = Hdf5Handle{Hdf5Error::check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), name_, "cannot open " + path), H5Dclose};
    Hdf5Handle space{Hdf5Error::check(H5Dget_space(ds_.get()), name_, "H5Dget_space"), H5Sclose};
    dims_.resize(std::size_t(H5Sget_simple_extent_ndims(space.get())));
    H5Sget_simple_extent_dims(space.get(), dims_.data(), nullptr);
  }
  hsize_t records() const { return dims_.empty() ? 0 : dims_[0]; }
  std::vector<hsize_t> record_shape() const { return {dims_.begin() + 1, dims_.end()}; }
  std::vector<double> read(hsize_t r) const {
    const std::vector<hsize_t> shape = record_shape();
    hsize_t size = 1;
    for (hsize_t d : shape) size *= d;
    std::vector<double> out(size);
    std::vector<hsize_t> start(dims_.size(), 0), count(dims_);
    start[0] = r, count[0] = 1;
    Hdf5Handle fs{Hdf5Error::check(H5Dget_space(ds_.get()), name_, "H5Dget_space"), H5Sclose};
    Hdf5Error::check(H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), name_,
                     "H5Sselect_hyperslab " + path_);
    Hdf5Handle ms{Hdf5Error::check(H5Screate_simple(1, &size, nullptr), name_, "H5Screate_simple"), H5Sclose};
    Hdf5Error::check(H5Dread(ds_.get(), H5T_NATIVE_DOUBLE, ms.get(), fs.get(), H5P_DEFAULT, out.data()), name_,
                     "cannot read " + path_);
    return out;
  }
  // The records with time <= t_end (this dataset is a time series).
  hsize_t count_until(double t_end) const {
    const double eps = 1e-12 * std::max(1.0, std::abs(t_end));
    hsize_t k = 0;
    while (k < records() && read(k)[0] <= t_end + eps) ++k;
    return k;
  }

private:
  std::string name_, path_;
  Hdf5Handle ds_;
  std::vector<hsize_t> dims_;
};
}  // namespace

ResultsFile::ProbeRows ResultsFile::copy_records_until(const fs::path& source, double t_end) {
  require_phase(true, "copy_records_until");
  const std::string src = source.string();
  const hid_t id = H5Fopen(src.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InputError(src, "", "cannot open the results of the run to continue: " + Hdf5Error::take_message());
  Hdf5Handle file{id, H5Fclose};
  auto copy = [&](const std::string& path, ExtendibleDataset& to, hsize_t k) {
    const RecordReader from(file.get(), path, src);
    if (from.record_shape() != to.record_shape() || from.records() < k)
      throw InputError(src, path, "has another shape (or fewer records) than the run continued now writes");
    for (hsize_t r = 0; r < k; ++r) to.append(from.read(r).data());
  };
  ProbeRows rows;
  if (probes_declared_) {
    const RecordReader time(file.get(), "/probes/time", src);
    const hsize_t k = time.count_until(t_end);
    std::optional<RecordReader> values;
    if (probe_values_) values.emplace(file.get(), "/probes/values", src);
    if (values && (values->record_shape() != probe_values_->record_shape() || values->records() < k))
      throw InputError(src, "/probes/values", "has another shape (or fewer records) than the run continued now writes");
    for (hsize_t r = 0; r < k; ++r) {
      rows.t.push_back(time.read(r)[0]);
      rows.values.push_back(values ? values->read(r) : std::vector<double>{});
      append_probes(rows.t.back(), rows.values.back());
    }
  }
  for (auto* m : {&meshes_, &particles_})
    for (auto& [name, s] : *m) {
      const RecordReader time(file.get(), s.group_path + "/time", src);
      const hsize_t k = time.count_until(t_end);
      for (std::size_t i = 0; i < s.fields.size(); ++i) copy(s.group_path + "/fields/" + s.fields[i].name, s.field_data[i], k);
      if (s.positions) copy(s.group_path + "/positions", *s.positions, k);
      for (hsize_t r = 0; r < k; ++r) {
        const double t = time.read(r)[0];
        s.time.append(&t);
        s.times.push_back(t);
      }
    }
  return rows;
}

void ResultsFile::flush() {
  require_phase(true, "flush");
  Hdf5Error::check(H5Fflush(file_.get(), H5F_SCOPE_GLOBAL), path_.string(), "cannot flush");
  // Only now may the XDMF mention the new records: they are on disk.
  if (!xdmf_path_.empty()) {
    std::vector<XdmfWriter::Entity> entities;
    for (const auto& key : entity_order_) {
      Series& s = key[0] == 'm' ? meshes_.at(key.substr(2)) : particles_.at(key.substr(2));
      entities.push_back(s.xdmf);
      entities.back().times = s.times;
    }
    XdmfWriter(path_.filename().string()).write(xdmf_path_, entities);
  }
  if (csv_) csv_->flush();
}

void ResultsFile::close() {
  if (closed_) return;
  std::exception_ptr err;
  try {
    if (started_) flush();
  } catch (...) {
    err = std::current_exception();
  }
  closed_ = true;
  // Close every dataset before the file so H5Fclose really closes it (and clears the SWMR flags).
  probe_time_.reset();
  probe_values_.reset();
  meshes_.clear();
  particles_.clear();
  const herr_t st = file_.reset();
  try {
    if (csv_) csv_->close();
  } catch (...) {
    if (!err) err = std::current_exception();
  }
  if (err) std::rethrow_exception(err);
  Hdf5Error::check(st, path_.string(), "cannot close HDF5 file");
}

}  // namespace mpsfem::io
