// CsvRecorder copies a cell whose value has the same bits as in the previous row from that
// row's text (issue 18 §5, docs/benchmarks.md "the output path (session 9, out18)"). These
// rows are written out by hand: each cell is the shortest text that reads back as the value,
// whether it was converted or copied, and -0 / 0 (equal doubles, different text) never share.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "kosmodyn/sim/recorder.hpp"
#include "test_systems.hpp"

namespace {

namespace fs = std::filesystem;
using kosmodyn::sim::CsvRecorder;
using kosmodyn::sim::OutputReason;
using kosmodyn::sim::SignalDecl;
using kosmodyn::sim::Vector;

/// Outputs are the three states themselves.
class Three final : public kosmodyn::sim::testing::QuietSystem {
 public:
  std::size_t state_size() const override { return 3; }
  kosmodyn::sim::RhsStatus derivatives(double, const Vector&, Vector& xdot) const override {
    xdot.setZero();
    return kosmodyn::sim::RhsStatus::Ok;
  }
  std::vector<SignalDecl> signals() const override { return {{"a", "m"}, {"b", "1"}, {"c", "s"}}; }
  void outputs(double, const Vector& x, Vector& y) const override { y = x; }
};

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(RecorderCellReuse, RepeatedAndChangingCellsAndSignedZeros) {
  const fs::path dir = fs::temp_directory_path() / ("kosmodyn_cell_reuse_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "t.csv";
  Three sys;
  {
    CsvRecorder rec(sys, file.string());
    const auto row = [&](double t, double a, double b, double c, OutputReason r = OutputReason::Grid) {
      rec.observe(t, (Vector(3) << a, b, c).finished(), r);
    };
    row(0.0, 0.1, 1.0 / 3.0, 0.0);
    row(1.0, 0.1, 1.0 / 3.0, -0.0);          // a, b repeat; c: -0 == 0, but written "-0"
    row(2.0, 0.1, 2.5e-300, -0.0);           // a, c repeat; the middle cell changes length
    row(2.0, 0.1, 2.5e-300, -0.0, OutputReason::EventBefore);  // a whole row repeated
    row(2.0, 123456789.125, 2.5e-300, 0.0, OutputReason::EventAfter);  // first and last change
    row(3.0, 123456789.125, 2.5e-300, 0.0);  // every output cell copied
    row(3.0, 123456789.125, 2.5e-300, 0.0, OutputReason::Final);  // dropped (same instant)
    EXPECT_EQ(rec.rows(), 6u);
    rec.close();
  }
  const std::vector<std::string> expected{"t [s],a [m],b [1],c [s]",
                                          "0,0.1,0.3333333333333333,0",
                                          "1,0.1,0.3333333333333333,-0",
                                          "2,0.1,2.5e-300,-0",
                                          "2,0.1,2.5e-300,-0",
                                          "2,123456789.125,2.5e-300,0",
                                          "3,123456789.125,2.5e-300,0"};
  EXPECT_EQ(lines_of(file), expected);
  fs::remove_all(dir);
}

}  // namespace
