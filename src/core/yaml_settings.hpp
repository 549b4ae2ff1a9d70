#pragma once
// Private helper for loaders: reads the fields of a settings table (mavmpc/core/setting_fields.hpp)
// from one YAML mapping. Values only, keeping the type and shape checks (a number, an integer, a
// 3-vector, two numbers, one of the words); each key given replaces that field, the others keep
// their value; the ranges are validate()'s (YamlMap::validate_at rethrows its error at the key's
// line). The caller calls finish(), so that a section may hold the fields of more than one table.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "core/yaml_map.hpp"
#include "mavmpc/core/setting_fields.hpp"

namespace mavmpc::detail {

template <class S, class Owner, class T>
void read_field(const YamlMap& m, const SettingField<Owner, T>& f, S* s) {
  T& v = f.of(*s);
  const Range any = Range::any();
  if constexpr (std::is_same_v<T, bool>) {
    v = m.boolean_or(f.key, v);
  } else if constexpr (std::is_enum_v<T>) {
    v = m.enum_choice_or(f.key, v, f.choices);
  } else if constexpr (std::is_same_v<T, std::optional<double>>) {
    if (m.has(f.key)) v = m.number(f.key, any);
  } else if constexpr (std::is_same_v<T, int>) {
    v = m.integer_or(f.key, v, -kAnyInt, kAnyInt);
  } else if constexpr (std::is_same_v<T, double>) {
    v = f.has(kSettingDegrees) ? m.angle_deg_or(f.key, v, any) : m.number_or(f.key, v, any);
  } else if constexpr (std::is_same_v<T, Vec3>) {
    v = m.vec3_or(f.key, v, any);
  } else {
    static_assert(std::is_same_v<T, Eigen::Vector2d>, "a field type the reader knows");
    if (m.has(f.key)) {
      const std::vector<double> q = m.numbers(f.key, 2, 2, any);
      v = Eigen::Vector2d(q[0], q[1]);
    }
  }
}

/// read_field for each field of the table the filter takes (table order).
template <class S, class Fields>
void read_fields(const YamlMap& m, const Fields& fields, S* s, FieldFilter filter = {}) {
  for_each_field(fields, [&](const auto& f) {
    if (filter.takes(f.flags)) read_field(m, f, s);
  });
}

/// read_fields for a mapping that must give every field but those flagged kSettingOptionalKey (a
/// missing key is an error naming it).
template <class S, class Fields>
void read_required_fields(const YamlMap& m, const Fields& fields, S* s) {
  for_each_field(fields, [&](const auto& f) {
    if (!f.has(kSettingOptionalKey)) m.raw(f.key);  // throws "missing required key" when absent
    read_field(m, f, s);
  });
}

/// A struct whose keys are required but those flagged kSettingOptionalKey, read from m
/// (defaults, then read_required_fields): for read_maps' list entries and such sub-sections.
template <class S>
S read_required(const YamlMap& m) {
  S s{};
  read_required_fields(m, S::fields(), &s);
  return s;
}

}  // namespace mavmpc::detail
