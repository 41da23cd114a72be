#include "kosmodyn/sim/state_layout.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace kosmodyn::sim {
namespace {

void check_name(std::string_view name) {
  if (name.empty()) throw std::invalid_argument("StateLayout: a state block needs a non-empty name");
  for (char c : name) {
    if (c == '[' || c == ']' || std::isspace(static_cast<unsigned char>(c))) {
      throw std::invalid_argument("StateLayout: state block name '" + std::string(name) +
                                  "' must not contain '[', ']' or whitespace (expected e.g. \"hub.w_B\")");
    }
  }
}

void check_scale(std::string_view name, double atol_scale) {
  if (!(atol_scale > 0.0) || !std::isfinite(atol_scale)) {
    throw std::invalid_argument("StateLayout: absolute-tolerance scale of block '" + std::string(name) +
                                "' must be positive and finite, got " + std::to_string(atol_scale));
  }
}

}  // namespace

Block StateLayout::add_block(std::string_view name, std::size_t size, double atol_scale) {
  check_name(name);
  if (size == 0) {
    throw std::invalid_argument("StateLayout: state block '" + std::string(name) + "' must have at least one component");
  }
  check_scale(name, atol_scale);
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    if (blocks_[k].name == name) {
      throw std::invalid_argument("StateLayout: duplicate state block '" + std::string(name) +
                                  "' (already declared as block " + std::to_string(k) + " at offset " +
                                  std::to_string(blocks_[k].offset) + ", size " +
                                  std::to_string(blocks_[k].size) + "); every component needs a unique name");
    }
  }
  BlockInfo info{std::string(name), size_, size, atol_scale};
  blocks_.push_back(info);
  size_ += size;
  return Block{info.offset, info.size};
}

const BlockInfo& StateLayout::block_info(std::size_t k) const {
  if (k >= blocks_.size()) {
    throw std::out_of_range("StateLayout: block index " + std::to_string(k) + " out of range (" +
                            std::to_string(blocks_.size()) + " blocks)");
  }
  return blocks_[k];
}

std::optional<Block> StateLayout::find(std::string_view name) const {
  for (const auto& b : blocks_) {
    if (b.name == name) return Block{b.offset, b.size};
  }
  return std::nullopt;
}

Block StateLayout::block(std::string_view name) const {
  if (auto b = find(name)) return *b;
  std::string known;
  for (const auto& b : blocks_) known += (known.empty() ? "" : ", ") + b.name;
  throw std::out_of_range("StateLayout: no state block named '" + std::string(name) + "' (declared: " +
                          (known.empty() ? std::string("none") : known) + ")");
}

std::size_t StateLayout::block_index_of(std::size_t i) const {
  if (i >= size_) {
    throw std::out_of_range("StateLayout: state index " + std::to_string(i) + " out of range (state size " +
                            std::to_string(size_) + ")");
  }
  // Blocks are contiguous and sorted by offset: binary search for the last offset <= i.
  auto it = std::upper_bound(blocks_.begin(), blocks_.end(), i,
                             [](std::size_t v, const BlockInfo& b) { return v < b.offset; });
  return static_cast<std::size_t>(std::distance(blocks_.begin(), it)) - 1;
}

std::string StateLayout::state_name(std::size_t i) const {
  const BlockInfo& b = blocks_[block_index_of(i)];
  if (b.size == 1) return b.name;
  return b.name + "[" + std::to_string(i - b.offset) + "]";
}

void StateLayout::set_atol_scale(std::string_view name, double atol_scale) {
  check_scale(name, atol_scale);
  for (auto& b : blocks_) {
    if (b.name == name) {
      b.atol_scale = atol_scale;
      return;
    }
  }
  (void)block(name);  // throws the "no such block" message
}

void StateLayout::absolute_tolerance_scale(Eigen::VectorXd& scale) const {
  scale.resize(static_cast<Eigen::Index>(size_));
  for (const auto& b : blocks_) {
    scale.segment(static_cast<Eigen::Index>(b.offset), static_cast<Eigen::Index>(b.size)).setConstant(b.atol_scale);
  }
}

}  // namespace kosmodyn::sim
