#include "io/checkpoint_file.hpp"

#include "core/error.hpp"
#include "io/hdf5_error.hpp"
#include "io/hdf5_objects.hpp"

#include <hdf5.h>

#include <system_error>

namespace mpsfem::io {

namespace fs = std::filesystem;

CheckpointWriter::CheckpointWriter(fs::path path) : path_(std::move(path)) {
  Hdf5Error::silence();
  tmp_ = path_;
  tmp_ += ".tmp";
  name_ = path_.string();
  const std::string t = tmp_.string();
  file_ = Hdf5Handle{Hdf5Error::check(H5Fcreate(t.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), t,
                                      "cannot create the checkpoint"),
                     H5Fclose};
  lcpl_ = Hdf5Handle{Hdf5Error::check(H5Pcreate(H5P_LINK_CREATE), t, "H5Pcreate"), H5Pclose};
  Hdf5Error::check(H5Pset_create_intermediate_group(lcpl_.get(), 1), t, "H5Pset_create_intermediate_group");
  Hdf5Objects(t).write_string_attribute(file_.get(), "format", "mpsfem-checkpoint");
}

void CheckpointWriter::write(const std::string& name, hid_t file_type, hid_t mem_type, std::size_t n,
                             const void* data) {
  const std::string t = tmp_.string(), what = "cannot write '" + path(name) + "'";
  const hsize_t dims = n;
  Hdf5Handle space{Hdf5Error::check(H5Screate_simple(1, &dims, nullptr), t, what), H5Sclose};
  Hdf5Handle ds{Hdf5Error::check(H5Dcreate2(file_.get(), path(name).c_str(), file_type, space.get(), lcpl_.get(),
                                            H5P_DEFAULT, H5P_DEFAULT),
                                 t, what),
                H5Dclose};
  if (n > 0) Hdf5Error::check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), t, what);
}

void CheckpointWriter::doubles(const std::string& name, std::vector<double>& v) {
  write(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.size(), v.data());
}
void CheckpointWriter::int64s(const std::string& name, std::vector<std::int64_t>& v) {
  write(name, H5T_STD_I64LE, H5T_NATIVE_INT64, v.size(), v.data());
}
void CheckpointWriter::uint32s(const std::string& name, std::vector<std::uint32_t>& v) {
  write(name, H5T_STD_U32LE, H5T_NATIVE_UINT32, v.size(), v.data());
}
void CheckpointWriter::bytes(const std::string& name, std::vector<std::uint8_t>& v) {
  write(name, H5T_STD_U8LE, H5T_NATIVE_UINT8, v.size(), v.data());
}

void CheckpointWriter::set_attribute(const std::string& name, const std::string& value) {
  Hdf5Objects(tmp_.string()).write_string_attribute(file_.get(), name, value);
}

void CheckpointWriter::commit() {
  const std::string t = tmp_.string();
  Hdf5Error::check(H5Fflush(file_.get(), H5F_SCOPE_GLOBAL), t, "cannot flush the checkpoint");
  if (file_.reset() < 0) throw std::runtime_error(t + ": cannot close the checkpoint: " + Hdf5Error::take_message());
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error(t + ": cannot rename the checkpoint to " + path_.string() + ": " + ec.message());
}

void CheckpointWriter::size_error(const std::string& name, std::size_t size) const {
  throw std::logic_error(name_ + ": '" + path(name) + "': " + std::to_string(size) + " elements where one was expected");
}

CheckpointReader::CheckpointReader(fs::path path) : path_(std::move(path)), name_(path_.string()) {
  Hdf5Error::silence();
  std::error_code ec;
  if (!fs::is_regular_file(path_, ec))
    throw InputError(name_, "", "no checkpoint here (a run writes one at its checkpoint interval and when it is "
                                "interrupted; a finished run has none)");
  const hid_t f = H5Fopen(name_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw InputError(name_, "", "not a readable HDF5 file: " + Hdf5Error::take_message());
  file_ = Hdf5Handle{f, H5Fclose};
  if (attribute("format") != "mpsfem-checkpoint") throw InputError(name_, "format", "not an mpsfem checkpoint");
}

std::string CheckpointReader::attribute(const std::string& name) const {
  if (H5Aexists(file_.get(), name.c_str()) <= 0) throw InputError(name_, name, "attribute missing from the checkpoint");
  Hdf5Handle a{Hdf5Error::check(H5Aopen(file_.get(), name.c_str(), H5P_DEFAULT), name_, "H5Aopen " + name), H5Aclose};
  Hdf5Handle type{Hdf5Error::check(H5Aget_type(a.get()), name_, "H5Aget_type"), H5Tclose};
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) <= 0)
    throw InputError(name_, name, "attribute is not a string");
  char* p = nullptr;
  Hdf5Error::check(H5Aread(a.get(), type.get(), &p), name_, "cannot read attribute " + name);
  std::string out = p ? p : "";
  H5free_memory(p);
  return out;
}

template <class T> void CheckpointReader::read(const std::string& name, hid_t mem_type, std::vector<T>& v) {
  const std::string full = path(name);
  if (H5Lexists(file_.get(), full.c_str(), H5P_DEFAULT) <= 0) {
    // H5Lexists fails on a missing intermediate group as well: both mean "not in this checkpoint"
    Hdf5Error::take_message();
    throw InputError(name_, full, "missing from the checkpoint (written by another version or another scene?)");
  }
  Hdf5Handle ds{Hdf5Error::check(H5Dopen2(file_.get(), full.c_str(), H5P_DEFAULT), name_, "cannot open " + full),
                H5Dclose};
  Hdf5Handle space{Hdf5Error::check(H5Dget_space(ds.get()), name_, "H5Dget_space"), H5Sclose};
  if (H5Sget_simple_extent_ndims(space.get()) != 1) throw InputError(name_, full, "not a 1-D dataset");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  v.resize(n);
  if (n > 0) Hdf5Error::check(H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), name_, "cannot read " + full);
}

void CheckpointReader::doubles(const std::string& name, std::vector<double>& v) { read(name, H5T_NATIVE_DOUBLE, v); }
void CheckpointReader::int64s(const std::string& name, std::vector<std::int64_t>& v) { read(name, H5T_NATIVE_INT64, v); }
void CheckpointReader::uint32s(const std::string& name, std::vector<std::uint32_t>& v) { read(name, H5T_NATIVE_UINT32, v); }
void CheckpointReader::bytes(const std::string& name, std::vector<std::uint8_t>& v) { read(name, H5T_NATIVE_UINT8, v); }

void CheckpointReader::size_error(const std::string& name, std::size_t size) const {
  throw InputError(name_, path(name), "holds " + std::to_string(size) + " values where one was expected");
}

}  // namespace mpsfem::io
