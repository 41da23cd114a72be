#include "kosmodyn/sim/state_layout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace ks = kosmodyn::sim;

TEST(StateLayout, OffsetsFollowDeclarationOrderAndNamesAreIndexed) {
  ks::StateLayout layout;
  const auto q = layout.add_fixed_block<4>("hub.q_BI");
  const auto w = layout.add_fixed_block<3>("hub.w_B", 1e-3);
  const auto om = layout.add_block("wheel1.Omega", 1, 10.0);
  EXPECT_EQ(q.offset, 0u);
  EXPECT_EQ(w.offset, 4u);
  EXPECT_EQ(om.offset, 7u);
  EXPECT_EQ(om.size, 1u);
  EXPECT_EQ(layout.size(), 8u);
  EXPECT_EQ(layout.block_count(), 3u);
  EXPECT_EQ(layout.state_name(0), "hub.q_BI[0]");
  EXPECT_EQ(layout.state_name(6), "hub.w_B[2]");
  EXPECT_EQ(layout.state_name(7), "wheel1.Omega");
  EXPECT_EQ(layout.block_index_of(5), 1u);
  EXPECT_THROW((void)layout.state_name(8), std::out_of_range);

  Eigen::VectorXd scale;
  layout.absolute_tolerance_scale(scale);
  ASSERT_EQ(scale.size(), 8);
  EXPECT_EQ(scale[3], 1.0);
  EXPECT_EQ(scale[4], 1e-3);
  EXPECT_EQ(scale[6], 1e-3);
  EXPECT_EQ(scale[7], 10.0);
  layout.set_atol_scale("hub.q_BI", 0.5);
  layout.absolute_tolerance_scale(scale);
  EXPECT_EQ(scale[0], 0.5);
  EXPECT_THROW(layout.set_atol_scale("hub.nope", 1.0), std::out_of_range);
}

TEST(StateLayout, HandlesViewTheStateWithoutCopying) {
  ks::StateLayout layout;
  const auto a = layout.add_fixed_block<3>("a.r_I");
  const auto b = layout.add_block("b.x", 2);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(layout.size()));
  a.of(x) = Eigen::Vector3d(1, 2, 3);
  b.of(x).setConstant(7.0);
  EXPECT_EQ(x[0], 1.0);
  EXPECT_EQ(x[2], 3.0);
  EXPECT_EQ(x[3], 7.0);
  EXPECT_EQ(x[4], 7.0);
  const Eigen::VectorXd& cx = x;
  const Eigen::Vector3d r = a.of(cx);
  EXPECT_EQ(r.y(), 2.0);
  EXPECT_EQ(layout.block("b.x").offset, 3u);
  EXPECT_FALSE(layout.find("c").has_value());
}

TEST(StateLayout, DuplicateAndMalformedBlocksAreRejectedWithClearMessages) {
  ks::StateLayout layout;
  layout.add_block("hub.w_B", 3);
  try {
    layout.add_block("hub.w_B", 3);
    FAIL() << "duplicate accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate state block 'hub.w_B'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(layout.add_block("", 1), std::invalid_argument);
  EXPECT_THROW(layout.add_block("x[0]", 1), std::invalid_argument);
  EXPECT_THROW(layout.add_block("has space", 1), std::invalid_argument);
  EXPECT_THROW(layout.add_block("zero", 0), std::invalid_argument);
  EXPECT_THROW(layout.add_block("neg", 1, -1.0), std::invalid_argument);
  EXPECT_THROW(layout.add_block("nan", 1, std::nan("")), std::invalid_argument);
  try {
    (void)layout.block("wheel9.Omega");
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("hub.w_B"), std::string::npos) << e.what();
  }
  EXPECT_EQ(layout.size(), 3u);  // failed declarations leave the layout unchanged
}
