// checkpoint.h5 round trips (every stored kind, scopes, scalars), its errors, its atomic commit,
// and ResultsFile::copy_records_until (the results a restarted run continues).
#include "io/checkpoint_file.hpp"
#include "io/results_file.hpp"

#include "core/error.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace mpsfem;
using namespace mpsfem::io;
using mpsfem::io::test::H5Reader;
using mpsfem::io::test::scratch_dir;

namespace {
enum class Kind : std::uint8_t { a = 0, b = 2 };

// One archive function for both directions, as the components write theirs.
struct Sample {
  double x = 0;
  long step = 0;
  bool flag = false;
  std::vector<double> d;
  std::vector<int> i;
  std::vector<std::uint32_t> u;
  std::vector<Kind> k;
  std::vector<Vec<2>> v;
  Eigen::VectorXd e;
  void archive(StateArchive& a) {
    a.value("x", x);
    a.value("step", step);
    a.value("flag", flag);
    StateArchive::Scope s(a, "arrays");
    a.doubles("d", d);
    a.integers("i", i);
    a.uint32s("u", u);
    a.enums("k", k);
    a.vecs<2>("v", v);
    a.vector("e", e);
  }
};
}  // namespace

TEST(ioCheckpoint, EveryKindRoundTripsBitForBit) {
  const auto dir = scratch_dir("checkpoint");
  Sample in;
  in.x = std::nextafter(0.1, 1.0);
  in.step = 1234567890123;
  in.flag = true;
  in.d = {1.0 / 3.0, -0.0, 1e-300, std::numeric_limits<double>::max()};
  in.i = {-7, 0, 2147483647};
  in.u = {0, 4294967295u};
  in.k = {Kind::b, Kind::a};
  in.v = {Vec<2>(0.5, -1.25), Vec<2>(std::sqrt(2.0), 3.0)};
  in.e = Eigen::VectorXd::LinSpaced(5, 0.0, 1.0);
  {
    CheckpointWriter w(dir / "checkpoint.h5");
    w.set_attribute("case", "demo");
    in.archive(w);
    EXPECT_FALSE(std::filesystem::exists(dir / "checkpoint.h5")) << "visible before commit()";
    w.commit();
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "checkpoint.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir / "checkpoint.h5.tmp"));
  CheckpointReader r(dir / "checkpoint.h5");
  EXPECT_EQ(r.attribute("case"), "demo");
  Sample out;
  out.archive(r);
  EXPECT_EQ(out.x, in.x);
  EXPECT_EQ(out.step, in.step);
  EXPECT_EQ(out.flag, in.flag);
  EXPECT_EQ(out.d, in.d);
  EXPECT_TRUE(std::signbit(out.d[1]));
  EXPECT_EQ(out.i, in.i);
  EXPECT_EQ(out.u, in.u);
  EXPECT_EQ(out.k, in.k);
  ASSERT_EQ(out.v.size(), 2u);
  EXPECT_EQ(out.v[1], in.v[1]);
  EXPECT_EQ(out.e, in.e);
  // the scope is a group in the file
  EXPECT_EQ(H5Reader(dir / "checkpoint.h5").read("/arrays/d").data, in.d);
}

TEST(ioCheckpoint, AnEmptyArrayRoundTrips) {
  const auto dir = scratch_dir("checkpoint_empty");
  std::vector<double> none;
  {
    CheckpointWriter w(dir / "c.h5");
    w.doubles("none", none);
    w.commit();
  }
  CheckpointReader r(dir / "c.h5");
  std::vector<double> back{1.0};
  r.doubles("none", back);
  EXPECT_TRUE(back.empty());
}

TEST(ioCheckpoint, ErrorsNameTheFileAndTheEntry) {
  const auto dir = scratch_dir("checkpoint_errors");
  try {
    CheckpointReader r(dir / "absent.h5");
    FAIL() << "no error for a missing checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.h5"), std::string::npos) << e.what();
  }
  {
    std::vector<double> two{1, 2};
    CheckpointWriter w(dir / "c.h5");
    w.doubles("two", two);
    w.commit();
  }
  CheckpointReader r(dir / "c.h5");
  std::vector<double> v;
  try {
    r.doubles("fluid/missing", v);
    FAIL() << "no error for a missing entry";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fluid/missing"), std::string::npos) << e.what();
  }
  double x = 0;
  EXPECT_THROW(r.value("two", x), InputError);  // two values where one is expected
  EXPECT_THROW(r.expect_size("two", 2, 3), InputError);
  EXPECT_THROW(r.attribute("case"), InputError);
  // a results file is not a checkpoint
  {
    ResultsFile f(dir / "results.h5");
    f.start();
  }
  EXPECT_THROW(CheckpointReader(dir / "results.h5"), InputError);
}

TEST(ioCheckpoint, AnUncommittedWriterLeavesThePreviousCheckpoint) {
  const auto dir = scratch_dir("checkpoint_keep");
  std::vector<double> first{1.0}, second{2.0};
  {
    CheckpointWriter w(dir / "c.h5");
    w.doubles("x", first);
    w.commit();
  }
  {
    CheckpointWriter w(dir / "c.h5");  // as a run killed while writing its next checkpoint
    w.doubles("x", second);
  }
  CheckpointReader r(dir / "c.h5");
  std::vector<double> back;
  r.doubles("x", back);
  EXPECT_EQ(back, first);
}

TEST(ioResultsFile, ARestartedFileTakesTheRecordsUpToTheCheckpoint) {
  const auto dir = scratch_dir("copy_records");
  auto declare = [](ResultsFile& f) {
    f.declare_probes({"a", "b"}, {"m", "Pa"});
    Eigen::MatrixXd nodes(4, 2);
    nodes << 0, 0, 1, 0, 1, 1, 0, 1;
    f.declare_mesh("plate", nodes, std::vector<int>{0, 1, 2, 3}, "Quadrilateral", {{"displacement", 2, "m"}});
    f.declare_particles("fluid", 3, 2, {{"pressure", 1, "Pa"}});
    f.start();
  };
  auto write = [](ResultsFile& f, int from, int to) {
    for (int k = from; k < to; ++k) {
      const double t = 0.1 * k;
      f.append_probes(t, {std::sin(t), std::cos(t)});
      Eigen::MatrixXd u = Eigen::MatrixXd::Constant(4, 2, t), x = Eigen::MatrixXd::Constant(3, 2, 2 * t),
                      p = Eigen::MatrixXd::Constant(3, 1, 3 * t);
      f.append_mesh_snapshot("plate", t, {u});
      f.append_particles("fluid", t, x, {p});
    }
  };
  {
    ResultsFile whole(dir / "whole.h5", {"", ""});
    declare(whole);
    write(whole, 0, 10);
  }
  {
    ResultsFile first(dir / "first.h5", {"", ""});  // ran to k = 7, checkpointed at k = 5
    declare(first);
    write(first, 0, 8);
  }
  {
    ResultsFile again(dir / "again.h5", {"", ""});
    declare(again);
    const auto rows = again.copy_records_until(dir / "first.h5", 0.1 * 5);
    ASSERT_EQ(rows.t.size(), 6u);
    EXPECT_EQ(rows.values[5][1], std::cos(0.1 * 5));
    write(again, 6, 10);
  }
  H5Reader w(dir / "whole.h5"), a(dir / "again.h5");
  for (const char* ds : {"/probes/time", "/probes/values", "/meshes/plate/time", "/meshes/plate/fields/displacement",
                         "/meshes/plate/positions", "/particles/fluid/positions", "/particles/fluid/fields/pressure"}) {
    const auto x = w.read(ds), y = a.read(ds);
    EXPECT_EQ(x.dims, y.dims) << ds;
    EXPECT_EQ(x.data, y.data) << ds;
  }
  // a source with another shape is refused, naming it
  {
    ResultsFile other(dir / "other.h5", {"", ""});
    other.declare_probes({"a"}, {"m"});
    other.start();
    try {
      other.copy_records_until(dir / "first.h5", 1.0);
      FAIL() << "no error for another probe count";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("first.h5"), std::string::npos) << e.what();
    }
  }
}
