#pragma once
// What a component needs to continue a run after a restart, written and read by one function:
//   void archive(StateArchive& a) { a.value("time", time_); a.vecs("position", x_); ... }
// saves when the archive is a writer and loads (resizing the vectors) when it is a reader, so the
// two directions cannot drift apart. Names are paths ("fluid/particles/position"); a Scope adds a
// prefix. The archive on disk is lib/io/checkpoint_file.hpp (HDF5); the solvers do not see HDF5.
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.hpp"
#include "core/vec.hpp"

namespace mpsfem {

class StateArchive {
public:
  virtual ~StateArchive() = default;
  virtual bool loading() const = 0;
  /// The file, for messages.
  virtual const std::string& file() const = 0;

  // The stored kinds. Loading resizes the vector to what was stored; a missing name is an
  // InputError naming the file and the name.
  virtual void doubles(const std::string& name, std::vector<double>& v) = 0;
  virtual void int64s(const std::string& name, std::vector<std::int64_t>& v) = 0;
  virtual void uint32s(const std::string& name, std::vector<std::uint32_t>& v) = 0;
  virtual void bytes(const std::string& name, std::vector<std::uint8_t>& v) = 0;

  /// Prefixes every name used while it lives ("fluid/" + name).
  class Scope {
  public:
    Scope(StateArchive& a, const std::string& prefix) : a_(a), saved_(a.prefix_) { a.prefix_ += prefix + "/"; }
    ~Scope() { a_.prefix_ = saved_; }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

  private:
    StateArchive& a_;
    std::string saved_;
  };

  void value(const std::string& name, double& x) {
    std::vector<double> v{x};
    doubles(name, v);
    x = one(name, v);
  }
  template <class I>
    requires std::is_integral_v<I>
  void value(const std::string& name, I& x) {
    std::vector<std::int64_t> v{static_cast<std::int64_t>(x)};
    int64s(name, v);
    x = static_cast<I>(one(name, v));
  }
  /// Integers of any width (and enums with an integer base) through int64.
  template <class I>
    requires(std::is_integral_v<I> || std::is_enum_v<I>) && (!std::is_same_v<I, std::uint32_t>) &&
            (!std::is_same_v<I, std::int64_t>) && (!std::is_same_v<I, std::uint8_t>)
  void integers(const std::string& name, std::vector<I>& v) {
    std::vector<std::int64_t> w(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) w[i] = static_cast<std::int64_t>(v[i]);
    int64s(name, w);
    if (loading()) {
      v.resize(w.size());
      for (std::size_t i = 0; i < w.size(); ++i) v[i] = static_cast<I>(w[i]);
    }
  }
  void integers(const std::string& name, std::vector<std::uint32_t>& v) { uint32s(name, v); }
  void integers(const std::string& name, std::vector<std::int64_t>& v) { int64s(name, v); }
  void integers(const std::string& name, std::vector<std::uint8_t>& v) { bytes(name, v); }

  /// Small enums (particle types) as bytes.
  template <class E>
    requires std::is_enum_v<E>
  void enums(const std::string& name, std::vector<E>& v) {
    std::vector<std::uint8_t> w(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) w[i] = static_cast<std::uint8_t>(v[i]);
    bytes(name, w);
    if (loading()) {
      v.resize(w.size());
      for (std::size_t i = 0; i < w.size(); ++i) v[i] = static_cast<E>(w[i]);
    }
  }

  template <int dim> void vecs(const std::string& name, std::vector<Vec<dim>>& v) {
    std::vector<double> w(dim * v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      for (int d = 0; d < dim; ++d) w[dim * i + d] = v[i][d];
    doubles(name, w);
    if (loading()) {
      v.resize(w.size() / dim);
      for (std::size_t i = 0; i < v.size(); ++i)
        for (int d = 0; d < dim; ++d) v[i][d] = w[dim * i + d];
    }
  }
  template <int dim> void value(const std::string& name, Vec<dim>& x) {
    std::vector<Vec<dim>> v{x};
    vecs<dim>(name, v);
    x = one(name, v);
  }

  void vector(const std::string& name, Eigen::VectorXd& x) {
    std::vector<double> w(x.data(), x.data() + x.size());
    doubles(name, w);
    if (loading()) x = Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
  }

  /// Loading: a stored array must have the size the freshly built scene gives it (same case,
  /// same resolution); InputError naming the file and the array otherwise.
  void expect_size(const std::string& name, std::size_t stored, std::size_t built) const {
    if (stored != built)
      throw InputError(file(), path(name), "holds " + std::to_string(stored) + " values, the case as built now has " +
                                               std::to_string(built) + " (another case or resolution?)");
  }

protected:
  /// The full name of `name` inside the current scopes.
  std::string path(const std::string& name) const { return prefix_ + name; }
  /// A loaded scalar: exactly one stored element.
  template <class T> const T& one(const std::string& name, const std::vector<T>& v) const {
    if (v.size() != 1) size_error(name, v.size());
    return v.front();
  }
  [[noreturn]] virtual void size_error(const std::string& name, std::size_t size) const = 0;

private:
  std::string prefix_;
};

}  // namespace mpsfem
