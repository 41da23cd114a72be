#pragma once
// Field tables: each parameter struct declares its scenario keys ONCE -- key, type, dimension
// (hence unit), range, default and a one-line description -- and the same table
//   * reads a YAML mapping into the struct (checked, SI, unknown keys rejected), and
//   * documents the keys in docs/scenario-reference.md (`kosmodyn schema`),
// so the loader and the reference cannot drift apart (design.md, convention 9).
//
// Example:
//
//   struct DamperSpec {
//     double mass_kg = 0;
//     double stiffness_N_per_m = 0;
//     std::optional<double> damping_N_s_per_m;   // optional, no default
//     std::string law;
//   };
//   const FieldTable<DamperSpec>& damper_table() {
//     static const FieldTable<DamperSpec> table{"damper", "A spring-mass damper.", {
//       quantity(&DamperSpec::mass_kg, "mass", dim::mass, required, Range::positive(), "Moving mass"),
//       quantity(&DamperSpec::stiffness_N_per_m, "stiffness", dim::stiffness, 10.0, Range::non_negative(), "Spring"),
//       optional_quantity(&DamperSpec::damping_N_s_per_m, "damping", dim::damping, Range::non_negative(), "Viscous damping"),
//       choice(&DamperSpec::law, "law", {"linear", "cubic"}, "linear", "Spring law"),
//     }};
//     return table;
//   }
//   DamperSpec spec = damper_table().read(node.child("damper"));
//
// A table-level `check` (last constructor argument) validates relations between fields
// (exactly one of two alternatives, lo < hi, ...) and reports them with node.fail(...).
// Nested sections use `section(&S::sub, "sub", sub_table(), "...")`: a missing section reads
// as an empty mapping, so it takes all its defaults (or reports its first required key).
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "kosmodyn/scenario/node.hpp"

namespace kosmodyn::scenario {

/// Documentation of one key (one row in the generated reference).
struct FieldDoc {
  std::string key;
  std::string type;         ///< "length", "integer", "one of: a, b", "3-vector (angular rate)", "section"
  std::string unit;         ///< SI unit ("m", "rad/s"), empty for non-physical fields
  std::string range;        ///< "> 0", "in [0, 1]", empty when unbounded
  std::string default_text; ///< "required", "optional", or the default value with unit
  std::string description;
  const struct TableDoc* child = nullptr;  ///< nested table (section or list of sections)
};

/// The type-erased face of a FieldTable, for the reference generator and key lists.
struct TableDoc {
  virtual ~TableDoc() = default;
  virtual const std::string& name() const = 0;
  virtual const std::string& description() const = 0;
  virtual std::vector<FieldDoc> field_docs() const = 0;
  virtual std::vector<std::string> keys() const = 0;
};

struct RequiredTag {};
/// Marks a field as required (no default).
inline constexpr RequiredTag required{};

/// Either required or a default value.
template <class T>
struct Default {
  bool is_required = false;
  T value{};
  Default(RequiredTag) : is_required(true), value(zero()) {}  // NOLINT(google-explicit-constructor)
  template <class U>
    requires std::convertible_to<U, T>
  Default(U&& v) : value(std::forward<U>(v)) {}  // NOLINT(google-explicit-constructor)

 private:
  // Eigen's default constructor leaves the coefficients uninitialised; a required field's
  // unused value must still be a defined value.
  static T zero() {
    if constexpr (requires { T::Zero(); }) {
      return T::Zero();
    } else {
      return T{};
    }
  }
};

template <class S>
struct Field {
  FieldDoc doc;
  /// Reads the field from the parent mapping into `out`; applies the default if absent.
  std::function<void(const Node& parent, S& out)> read;
};

template <class S>
class FieldTable final : public TableDoc {
 public:
  using Check = std::function<void(const Node& node, S& value)>;
  FieldTable(std::string name, std::string description, std::vector<Field<S>> fields, Check check = {})
      : name_(std::move(name)), description_(std::move(description)), fields_(std::move(fields)), check_(std::move(check)) {}

  /// Reads `node` (a mapping) into a default-constructed S: unknown keys rejected, every
  /// field read and range-checked, then the table-level check.
  S read(const Node& node) const {
    S out{};
    read_into(node, out);
    return out;
  }
  void read_into(const Node& node, S& out) const {
    node.require_map("keys of " + name_);
    node.reject_unknown_keys(keys());
    for (const auto& f : fields_) f.read(node, out);
    if (check_) check_(node, out);
  }

  const std::string& name() const override { return name_; }
  const std::string& description() const override { return description_; }
  std::vector<FieldDoc> field_docs() const override {
    std::vector<FieldDoc> out;
    for (const auto& f : fields_) out.push_back(f.doc);
    return out;
  }
  std::vector<std::string> keys() const override {
    std::vector<std::string> out;
    for (const auto& f : fields_) out.push_back(f.doc.key);
    return out;
  }

 private:
  std::string name_, description_;
  std::vector<Field<S>> fields_;
  Check check_;
};

// ---- helpers for the makers ----------------------------------------------------------------

namespace detail {
inline std::string with_unit(const std::string& v, const Dimension& d) {
  const std::string u = si_unit(d);
  return u == "1" ? v : v + " " + u;
}
inline std::string vec_text(const Eigen::Vector3d& v) {
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
  std::string s(1, '[');
  for (int i = 0; i < 3; ++i) {
    if (i) s += ", ";
    s += format_number(v[i]);
  }
  s += ']';
  return s;
}
inline std::string type_of(const Dimension& d) { return d == dim::none ? "number" : dimension_phrase(d).substr(dimension_phrase(d).find(' ') + 1); }
inline std::string unit_of(const Dimension& d) {
  const std::string u = si_unit(d);
  return u == "1" ? "" : u;
}
inline std::string choices_text(const std::vector<std::string>& c) {
  std::string s = "one of: ";
  for (std::size_t i = 0; i < c.size(); ++i) s += (i ? ", " : "") + c[i];
  return s;
}
}  // namespace detail

/// A scalar physical quantity (SI double member).
template <class S>
Field<S> quantity(double S::*member, std::string key, Dimension d, Default<double> def, Range range, std::string description) {
  FieldDoc doc{key, detail::type_of(d), detail::unit_of(d), range.text(), def.is_required ? "required" : detail::with_unit(format_number(def.value), d),
               std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) {
              out.*member = c->as_quantity(d, range);
            } else if (def.is_required) {
              parent.child(key, dimension_phrase(d) + " (" + unit_examples(d) + ")");
            } else {
              out.*member = def.value;
            }
          }};
}

/// An optional scalar quantity with no default (std::optional member; empty when absent).
template <class S>
Field<S> optional_quantity(std::optional<double> S::*member, std::string key, Dimension d, Range range, std::string description) {
  FieldDoc doc{key, detail::type_of(d), detail::unit_of(d), range.text(), "optional", std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) out.*member = c->as_quantity(d, range);
          }};
}

template <class S>
Field<S> integer(long long S::*member, std::string key, Default<long long> def, Range range, std::string description) {
  FieldDoc doc{key, "integer", "", range.text(), def.is_required ? "required" : std::to_string(def.value), std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) {
              out.*member = c->as_integer(range);
            } else if (def.is_required) {
              parent.child(key, "an integer");
            } else {
              out.*member = def.value;
            }
          }};
}

template <class S>
Field<S> boolean(bool S::*member, std::string key, Default<bool> def, std::string description) {
  FieldDoc doc{key, "boolean", "", "", def.is_required ? "required" : (def.value ? "true" : "false"), std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) {
              out.*member = c->as_bool();
            } else if (def.is_required) {
              parent.child(key, "true or false");
            } else {
              out.*member = def.value;
            }
          }};
}

template <class S>
Field<S> text(std::string S::*member, std::string key, Default<std::string> def, std::string description) {
  FieldDoc doc{key, "string", "", "", def.is_required ? "required" : (def.value.empty() ? "\"\"" : "\"" + def.value + "\""),
               std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) {
              out.*member = c->as_string();
            } else if (def.is_required) {
              parent.child(key, "a string");
            } else {
              out.*member = def.value;
            }
          }};
}

/// A string from a fixed set of choices.
template <class S>
Field<S> choice(std::string S::*member, std::string key, std::vector<std::string> choices, Default<std::string> def,
                std::string description) {
  FieldDoc doc{key, detail::choices_text(choices), "", "", def.is_required ? "required" : def.value, std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) {
              out.*member = c->as_choice(choices);
            } else if (def.is_required) {
              parent.choice(key, choices);
            } else {
              out.*member = def.value;
            }
          }};
}

template <class S>
Field<S> vec3(Eigen::Vector3d S::*member, std::string key, Dimension d, Default<Eigen::Vector3d> def, std::string description) {
  FieldDoc doc{key, "3-vector (" + detail::type_of(d) + ")", detail::unit_of(d), "",
               def.is_required ? "required" : detail::with_unit(detail::vec_text(def.value), d), std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) {
              out.*member = c->as_vec3(d);
            } else if (def.is_required) {
              parent.vec3(key, d);
            } else {
              out.*member = def.value;
            }
          }};
}

template <class S>
Field<S> optional_vec3(std::optional<Eigen::Vector3d> S::*member, std::string key, Dimension d, std::string description) {
  FieldDoc doc{key, "3-vector (" + detail::type_of(d) + ")", detail::unit_of(d), "", "optional", std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) out.*member = c->as_vec3(d);
          }};
}

template <class S>
Field<S> optional_mat3(std::optional<Eigen::Matrix3d> S::*member, std::string key, Dimension d, std::string description) {
  FieldDoc doc{key, "3x3 matrix (" + detail::type_of(d) + ")", detail::unit_of(d), "", "optional", std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) out.*member = c->as_mat3(d);
          }};
}

/// A list of quantities (any length; `each` checks every element). Absent: empty list.
template <class S>
Field<S> quantity_list(std::vector<double> S::*member, std::string key, Dimension d, Range each, std::string description) {
  FieldDoc doc{key, "list (" + detail::type_of(d) + ")", detail::unit_of(d), each.text(), "[]", std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) out.*member = c->as_quantity_list(d, each);
          }};
}

/// A nested section read by its own table. Absent: read as an empty mapping (all defaults).
template <class S, class C>
Field<S> section(C S::*member, std::string key, const FieldTable<C>& table, std::string description) {
  FieldDoc doc{key, "section `" + table.name() + "`", "", "", "see section", std::move(description), &table};
  const FieldTable<C>* t = &table;
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) {
              t->read_into(*c, out.*member);
            } else {
              t->read_into(parent.missing_section(key), out.*member);
            }
          }};
}

/// An optional nested section (std::optional member; empty when absent).
template <class S, class C>
Field<S> optional_section(std::optional<C> S::*member, std::string key, const FieldTable<C>& table, std::string description) {
  FieldDoc doc{key, "section `" + table.name() + "`", "", "", "optional", std::move(description), &table};
  const FieldTable<C>* t = &table;
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) out.*member = t->read(*c);
          }};
}

/// A list of sections, each read by `table`. Absent: empty list.
template <class S, class C>
Field<S> section_list(std::vector<C> S::*member, std::string key, const FieldTable<C>& table, std::string description) {
  FieldDoc doc{key, "list of `" + table.name() + "`", "", "", "[]", std::move(description), &table};
  const FieldTable<C>* t = &table;
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) {
              (out.*member).clear();
              for (const Node& e : c->elements("a list of " + t->name() + " sections")) (out.*member).push_back(t->read(e));
            }
          }};
}

}  // namespace kosmodyn::scenario
