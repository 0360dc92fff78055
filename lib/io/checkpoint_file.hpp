#pragma once
// checkpoint.h5: the state a run needs to continue (lib/core/state_archive.hpp), one HDF5 file
// of plain datasets (one per name, 1-D) with string attributes on the root saying what wrote it
// (case, tier, resolved parameters, code revision). Written to <path>.tmp and renamed over
// <path> on commit(), so a kill while writing leaves the previous checkpoint intact.
#include <filesystem>
#include <map>
#include <string>

#include "core/state_archive.hpp"
#include "io/hdf5_handle.hpp"

namespace mpsfem::io {

class CheckpointWriter final : public StateArchive {
public:
  /// Creates <path>.tmp. Throws std::runtime_error naming it when HDF5 cannot.
  explicit CheckpointWriter(std::filesystem::path path);
  bool loading() const override { return false; }
  const std::string& file() const override { return name_; }
  void doubles(const std::string& name, std::vector<double>& v) override;
  void int64s(const std::string& name, std::vector<std::int64_t>& v) override;
  void uint32s(const std::string& name, std::vector<std::uint32_t>& v) override;
  void bytes(const std::string& name, std::vector<std::uint8_t>& v) override;
  void set_attribute(const std::string& name, const std::string& value);
  /// Closes the file and renames it over `path` (atomic on POSIX).
  void commit();

private:
  void write(const std::string& name, hid_t file_type, hid_t mem_type, std::size_t n, const void* data);
  [[noreturn]] void size_error(const std::string& name, std::size_t size) const override;
  std::filesystem::path path_, tmp_;
  std::string name_;
  Hdf5Handle file_, lcpl_;
};

class CheckpointReader final : public StateArchive {
public:
  /// Opens `path`; InputError naming it if it is missing or not a checkpoint.
  explicit CheckpointReader(std::filesystem::path path);
  bool loading() const override { return true; }
  const std::string& file() const override { return name_; }
  void doubles(const std::string& name, std::vector<double>& v) override;
  void int64s(const std::string& name, std::vector<std::int64_t>& v) override;
  void uint32s(const std::string& name, std::vector<std::uint32_t>& v) override;
  void bytes(const std::string& name, std::vector<std::uint8_t>& v) override;
  /// A root attribute; InputError naming the file when it is absent.
  std::string attribute(const std::string& name) const;

private:
  template <class T> void read(const std::string& name, hid_t mem_type, std::vector<T>& v);
  [[noreturn]] void size_error(const std::string& name, std::size_t size) const override;
  std::filesystem::path path_;
  std::string name_;
  Hdf5Handle file_;
};

}  // namespace mpsfem::io
