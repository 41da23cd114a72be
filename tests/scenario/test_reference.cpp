// docs/scenario-reference.md is generated from the field tables (`kosmodyn schema`); the
// committed file must equal the generated text, so the reference cannot drift from the loader.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "kosmodyn/scenario/reference.hpp"
#include "oscillator_kind.hpp"

namespace ks = kosmodyn::scenario;

TEST(Reference, CommittedFileEqualsGeneratedText) {
  std::ifstream in(std::string(KOSMODYN_SOURCE_DIR) + "/docs/scenario-reference.md");
  ASSERT_TRUE(in) << "docs/scenario-reference.md is missing";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string generated = ks::scenario_reference_markdown(ks::builtin_registry());
  EXPECT_TRUE(ss.str() == generated)
      << "docs/scenario-reference.md is out of date: regenerate it with\n"
         "  build/kosmodyn schema --out docs/scenario-reference.md";
}

TEST(Reference, DocumentsEveryTableOfAKind) {
  const std::string md = ks::scenario_reference_markdown(kosmodyn::test::test_registry());
  EXPECT_NE(md.find("## Keys of every scenario"), std::string::npos);
  EXPECT_NE(md.find("### Section `integrator`"), std::string::npos);
  EXPECT_NE(md.find("### Section `run`"), std::string::npos);
  EXPECT_NE(md.find("| `oscillator` | Test-only harmonic oscillator. |"), std::string::npos);
  EXPECT_NE(md.find("## Kind `oscillator`"), std::string::npos);
  // A row: key, type, unit, range, default, description, all from the table.
  EXPECT_NE(md.find("| `omega` | angular rate | `rad/s` | > 0 | required | Natural frequency |"), std::string::npos);
  EXPECT_NE(md.find("| `rtol` | number |  | in [1e-14, 0.1] | 1e-09 | Relative tolerance (adaptive methods) |"), std::string::npos);
  EXPECT_NE(md.find("| `rpm` | 0.10471975511965977 rad/s | an angular rate | revolution per minute |"), std::string::npos);
}
