#pragma once
/// \file A settings struct's fields, declared once: each field's file key, member, unit, allowed
/// range and one doc line, in a table beside the struct (`static auto fields()`); its default is
/// the struct's own initialiser. The YAML readers (src/core/yaml_settings.hpp), validate()
/// (validate_fields below), the Python bindings, the JSON output (src/core/settings_json.hpp) and
/// the docs' key tables (src/experiment/settings_docs.cpp) are all driven by that table.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/enum_names.hpp"
#include "mavmpc/core/types.hpp"

namespace mavmpc {

/// What else a field is (bits of SettingField::flags).
enum SettingFlag : unsigned {
  kSettingDegrees = 1u << 0,     ///< held in radians, given in degrees under a key ending "_deg"
  kSettingCostWeight = 1u << 1,  ///< a weight of the MPC cost (results.json `weights`)
  /// An MPC cost setting that the `nmpc:` section may give for the NMPC only.
  kSettingPerController = 1u << 2,
  /// Given once under `controller:` for both MPCs (deadline_us), not in the MPC's own section.
  kSettingControllerKey = 1u << 3,
  /// In a section whose keys are required (the vehicle file's), one that may be left out: its
  /// default stands.
  kSettingOptionalKey = 1u << 4,
  /// Read-only in Python: other data are derived from it when the file is loaded (the arm
  /// length gives the rotor positions).
  kSettingFixedAfterLoad = 1u << 5,
};

/// One field of the settings struct S (or of a base of it), of type T: double, int, bool, Vec3,
/// Eigen::Vector2d, std::optional<double> or an enum with its words (`choices`, the enum's table
/// of mavmpc/core/enum_names.hpp).
template <class S, class T>
struct SettingField {
  using Struct = S;
  using Type = T;
  const char* key;   ///< the file key (YAML, docs, validate()'s field name)
  const char* attr;  ///< the member's name (Python attribute, JSON key)
  T S::*member;
  const char* unit;  ///< "" when the field has none
  Range range;       ///< of a number, or of each entry of a vector; unused for bool and enums
  const char* doc;   ///< one line
  unsigned flags = 0;
  EnumNames<T> choices = {};

  /// The same field under a member name other than its key (a key of another section's
  /// vocabulary, e.g. `stale_state_timeout_s` for timeout_s).
  constexpr SettingField named(const char* member_name) const {
    SettingField f = *this;
    f.attr = member_name;
    return f;
  }
  constexpr SettingField with(unsigned more_flags) const {
    SettingField f = *this;
    f.flags |= more_flags;
    return f;
  }
  bool has(unsigned flag) const { return (flags & flag) == flag; }
  T& of(S& s) const { return s.*member; }
  const T& of(const S& s) const { return s.*member; }
};

/// A number, an integer, a bool, a vector or an optional number (key = member name).
template <class S, class T>
constexpr SettingField<S, T> setting(const char* key, T S::*member, const char* unit, Range range,
                                     const char* doc) {
  return {key, key, member, unit, range, doc};
}

/// An angle held in radians (member `attr`) and given in degrees under `key_deg`; the range is
/// in degrees.
template <class S>
constexpr SettingField<S, double> angle_setting_deg(const char* key_deg, const char* attr,
                                                    double S::*member, Range range_deg,
                                                    const char* doc) {
  return {key_deg, attr, member, "deg", range_deg, doc, kSettingDegrees};
}

/// An enum given as one of its words.
template <class S, class E, std::size_t N>
constexpr SettingField<S, E> choice_setting(const char* key, E S::*member,
                                            const EnumName<E> (&choices)[N], const char* doc) {
  return {key, key, member, "", Range::any(), doc, 0, choices};
}

namespace setting_detail {
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};
}  // namespace setting_detail

/// f(field) for each field of the table.
template <class Fields, class F>
void for_each_field(const Fields& fields, F&& f) {
  std::apply([&](const auto&... field) { (f(field), ...); }, fields);
}

/// The fields a use takes: those with every bit of all_of and none of none_of.
struct FieldFilter {
  unsigned all_of = 0;
  unsigned none_of = 0;
  bool takes(unsigned flags) const { return (flags & all_of) == all_of && (flags & none_of) == 0; }
};

/// The word of an enum field's value ("" if the value has none).
template <class S, class E>
const char* choice_word(const SettingField<S, E>& f, E value) {
  return enum_name(f.choices, value, "");
}

/// "a, b or c": the words of an enum field.
template <class S, class E>
std::string choice_words(const SettingField<S, E>& f, const char* last_separator = " or ") {
  return enum_words(f.choices, last_separator);
}

/// Checks one field of s against its range (or its words), naming it prefix + key: throws
/// ConfigError "<where>: '<prefix><key>' = <value>: must be <range>" (vectors "<key>[i]").
template <class S, class Owner, class T>
void validate_field(const S& s, const SettingField<Owner, T>& f, const std::string& where,
                    const std::string& prefix) {
  const std::string name = prefix + f.key;
  const T& v = f.of(s);
  if constexpr (std::is_same_v<T, bool>) {
    (void)v;
  } else if constexpr (std::is_enum_v<T>) {
    if (*choice_word(f, v) == '\0') {
      throw ConfigError(where + ": '" + name + "' = " + std::to_string(static_cast<int>(v)) +
                        ": must be " + choice_words(f));
    }
  } else if constexpr (setting_detail::IsOptional<T>::value) {
    if (v) require_in_range(where, name, *v, f.range);
  } else if constexpr (std::is_arithmetic_v<T>) {
    if (f.has(kSettingDegrees)) {
      require_angle_in_range_deg(where, name, v, f.range);
    } else {
      require_in_range(where, name, static_cast<double>(v), f.range);
    }
  } else {
    require_each_in_range(where, name, v, f.range);
  }
}

/// validate_field for each field the filter takes, in table order.
template <class S, class Fields>
void validate_fields(const S& s, const Fields& fields, const std::string& where,
                     const std::string& prefix = "", FieldFilter filter = {}) {
  for_each_field(fields, [&](const auto& f) {
    if (filter.takes(f.flags)) validate_field(s, f, where, prefix);
  });
}

/// The value of one field as the files and docs write it: numbers compactly, vectors
/// "(a, b, c)", angles in degrees, enums by their word, an empty optional "none".
template <class S, class Owner, class T>
std::string field_text(const S& s, const SettingField<Owner, T>& f) {
  const T& v = f.of(s);
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_enum_v<T>) {
    return choice_word(f, v);
  } else if constexpr (setting_detail::IsOptional<T>::value) {
    return v ? format_number(*v) : "none";
  } else if constexpr (std::is_arithmetic_v<T>) {
    return format_number(f.has(kSettingDegrees) ? v * 180.0 / kPi : static_cast<double>(v));
  } else {
    std::string t = "(";
    for (int i = 0; i < static_cast<int>(v.size()); ++i) {
      t += (i ? ", " : "") + format_number(v(i));
    }
    return t + ")";
  }
}

/// What a field allows, in words: "in (0, 1]", "each >= 0", "auto, condensed or riccati",
/// "true or false".
template <class Owner, class T>
std::string field_allowed(const SettingField<Owner, T>& f) {
  if constexpr (std::is_same_v<T, bool>) {
    return "true or false";
  } else if constexpr (std::is_enum_v<T>) {
    return choice_words(f);
  } else if constexpr (setting_detail::IsOptional<T>::value) {
    return f.range.describe() + ", or none";
  } else if constexpr (std::is_arithmetic_v<T>) {
    return std::is_integral_v<T> ? "an integer " + f.range.describe() : f.range.describe();
  } else {
    return "each " + f.range.describe();
  }
}

/// The field's shape in words ("number", "integer", "3-vector", ...).
template <class Owner, class T>
const char* field_type(const SettingField<Owner, T>&) {
  if constexpr (std::is_same_v<T, bool>) {
    return "bool";
  } else if constexpr (std::is_enum_v<T>) {
    return "word";
  } else if constexpr (setting_detail::IsOptional<T>::value) {
    return "number or none";
  } else if constexpr (std::is_integral_v<T>) {
    return "integer";
  } else if constexpr (std::is_arithmetic_v<T>) {
    return "number";
  } else if constexpr (T::SizeAtCompileTime == 2) {
    return "2-vector";
  } else {
    return "3-vector";
  }
}

}  // namespace mavmpc
