#pragma once
// The state vector of a system, assembled from named blocks that components declare.
//
// Every component that owns continuous states (a hub's attitude and rate, a wheel's speed, a
// tether's length) declares them once at assembly time:
//
//   StateLayout layout;
//   auto q  = layout.add_fixed_block<4>("hub.q_BI");      // FixedBlock<4>
//   auto w  = layout.add_fixed_block<3>("hub.w_B", 1e-3); // atol scale 1e-3 for this block
//   auto Om = layout.add_block("wheel1.Omega", 1);         // Block (run-time size)
//   ...
//   q.of(x) = math::quat_identity();   // an Eigen view into x, no copy
//
// Why a layout object instead of hand-counted offsets: the offsets of a block never drift from
// its name, two components cannot silently claim the same name (a duplicate is an error at
// assembly, the Basilisk bug class named in design.md "conventions" 6), the integrator's error
// messages name the state ("state 5 (hub.w_B[2]) is NaN"), and absolute-tolerance scales are
// declared beside the state they belong to.
//
// Offsets are assigned in declaration order; the layout only grows. A handle is a plain value
// (offset, size); it is valid for every state vector of this layout's size.
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kosmodyn::sim {

/// Handle of a block whose size is known at run time. Obtained from StateLayout::add_block.
struct Block {
  std::size_t offset = 0;
  std::size_t size = 0;

  /// View of this block inside x (x must have the layout's size; checked in debug builds by Eigen).
  template <class Derived>
  auto of(Eigen::MatrixBase<Derived>& x) const {
    return x.segment(static_cast<Eigen::Index>(offset), static_cast<Eigen::Index>(size));
  }
  template <class Derived>
  auto of(const Eigen::MatrixBase<Derived>& x) const {
    return x.segment(static_cast<Eigen::Index>(offset), static_cast<Eigen::Index>(size));
  }
};

/// Handle of a block of compile-time size N (a quaternion, a 3-vector). The view it returns is a
/// fixed-size Eigen segment, so right-hand sides pay nothing for the indirection.
template <int N>
struct FixedBlock {
  static_assert(N > 0, "a state block has at least one component");
  std::size_t offset = 0;
  static constexpr std::size_t size = static_cast<std::size_t>(N);

  template <class Derived>
  auto of(Eigen::MatrixBase<Derived>& x) const {
    return x.template segment<N>(static_cast<Eigen::Index>(offset));
  }
  template <class Derived>
  auto of(const Eigen::MatrixBase<Derived>& x) const {
    return x.template segment<N>(static_cast<Eigen::Index>(offset));
  }
  /// The same block as a run-time-sized handle.
  Block block() const { return Block{offset, size}; }
};

/// Description of one declared block.
struct BlockInfo {
  std::string name;
  std::size_t offset = 0;
  std::size_t size = 0;
  double atol_scale = 1.0;  ///< the integrator uses atol * atol_scale for every component
};

class StateLayout {
 public:
  /// Declares a block of `size` components named `name` (e.g. "hub.w_B", "wheel1.Omega").
  /// Throws std::invalid_argument for an empty name, a name with '[' or ']' or whitespace
  /// (they would make state_name() ambiguous), size 0, a non-positive or non-finite atol
  /// scale, and a name already declared (with both declarations' positions in the message).
  Block add_block(std::string_view name, std::size_t size, double atol_scale = 1.0);

  template <int N>
  FixedBlock<N> add_fixed_block(std::string_view name, double atol_scale = 1.0) {
    const Block b = add_block(name, static_cast<std::size_t>(N), atol_scale);
    return FixedBlock<N>{b.offset};
  }

  /// Total number of components.
  std::size_t size() const { return size_; }
  std::size_t block_count() const { return blocks_.size(); }
  const BlockInfo& block_info(std::size_t k) const;
  const std::vector<BlockInfo>& blocks() const { return blocks_; }

  /// The block called `name`, if declared.
  std::optional<Block> find(std::string_view name) const;
  /// The block called `name`; throws std::out_of_range naming the missing block and listing
  /// the declared ones.
  Block block(std::string_view name) const;
  /// Index of the block containing component i; throws std::out_of_range when i >= size().
  std::size_t block_index_of(std::size_t i) const;

  /// "hub.w_B[2]" for a component of a multi-component block, "wheel1.Omega" for a
  /// one-component block. Throws std::out_of_range when i >= size().
  std::string state_name(std::size_t i) const;

  /// Changes the absolute-tolerance scale of a declared block (same checks as add_block).
  void set_atol_scale(std::string_view name, double atol_scale);
  /// scale[i] = atol_scale of the block containing i; scale is resized to size().
  void absolute_tolerance_scale(Eigen::VectorXd& scale) const;

 private:
  std::vector<BlockInfo> blocks_;
  std::size_t size_ = 0;
};

}  // namespace kosmodyn::sim
