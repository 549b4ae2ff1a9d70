#pragma once
// Private helper for loaders: reads one YAML mapping with strict checking. Every read names the
// key, so a missing key, a wrong type or an out-of-range value raises a ConfigError that names the
// source file, the line, the full key path, the value and what is allowed; keys that were never
// read are reported by finish() as unknown (a typo must not fall back to a default).

#include <yaml-cpp/yaml.h>

#include <limits>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mavmpc/core/config_error.hpp"
#include "mavmpc/core/enum_names.hpp"
#include "mavmpc/core/types.hpp"

namespace mavmpc::detail {

/// Bounds of an integer read as a value only (integer(key, -kAnyInt, kAnyInt)): what an int
/// holds; its range is the settings' validate()'s.
constexpr int kAnyInt = std::numeric_limits<int>::max();

class YamlMap {
 public:
  /// node must be a mapping; source names the file (or "<string>"); path is the key prefix.
  /// A key given twice is an error naming both lines (YAML would keep the first silently).
  YamlMap(const YAML::Node& node, std::string source, std::string path = "");

  /// Parses text (throws ConfigError naming source and line on a YAML syntax error).
  static YamlMap parse(const std::string& text, const std::string& source);
  /// Reads and parses a file (throws ConfigError if it cannot be read).
  static YamlMap load_file(const std::string& path);

  /// Whether the key is present; also records it as a key this mapping accepts (listed by
  /// finish() when it meets an unknown key).
  bool has(const std::string& key) const;
  std::vector<std::string> keys() const;

  double number(const std::string& key, const Range& range) const;
  double number_or(const std::string& key, double fallback, const Range& range) const;
  /// An angle given in degrees under a key ending in "_deg", returned in radians.
  double angle_deg(const std::string& key, const Range& range_deg) const;
  double angle_deg_or(const std::string& key, double fallback_rad, const Range& range_deg) const;
  int integer(const std::string& key, int min, int max) const;
  int integer_or(const std::string& key, int fallback, int min, int max) const;
  bool boolean(const std::string& key) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text_or(const std::string& key, const std::string& fallback) const;
  /// One of the allowed words.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string choice_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& allowed) const;
  /// One of an enum's words (its table, mavmpc/core/enum_names.hpp), as its value; the error
  /// lists the table's words as choice() does.
  template <class Table>
  auto enum_choice(const std::string& key, const Table& names) const {
    return *enum_from_name(names, choice(key, enum_word_list(names)));
  }
  template <class Table, class E>
  E enum_choice_or(const std::string& key, E fallback, const Table& names) const {
    used_->insert(key);
    return has(key) ? enum_choice(key, names) : fallback;
  }
  std::vector<double> numbers(const std::string& key, std::size_t min_count, std::size_t max_count,
                              const Range& range) const;
  Vec3 vec3(const std::string& key, const Range& range) const;
  Vec3 vec3_or(const std::string& key, const Vec3& fallback, const Range& range) const;
  YamlMap map(const std::string& key) const;
  /// A sequence of mappings.
  std::vector<YamlMap> maps(const std::string& key) const;
  /// The optional sequence of mappings under `key`: each read by read(map), which returns the
  /// value, then finished (finish()), and the values appended to *out in order.
  template <class T, class Read>
  void read_maps(const std::string& key, std::vector<T>* out, const Read& read) const {
    if (!has(key)) return;
    for (const YamlMap& m : maps(key)) {
      T value = read(m);
      m.finish();
      out->push_back(std::move(value));
    }
  }
  /// The raw node (marks the key as used); for nodes that may be a scalar or a mapping.
  YAML::Node raw(const std::string& key) const;

  /// Throws ConfigError naming the first key that was never read, with the keys allowed here.
  void finish() const;

  const std::string& source() const { return source_; }
  std::string where(const std::string& key) const;  ///< "file:line: key path"
  std::string full_key(const std::string& key) const;
  /// ConfigError with "<file>:<line>: '<key>' ..." prefix.
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  /// Rethrows the ConfigError of a settings' validate(where), "<where>: '<field>' <rest>", at the
  /// line of the field in this mapping: "<file>:<line>: '<path>.<field>' <rest>". The field may
  /// be a path into nested mappings and lists ("limits.roll_max_deg", "gusts[1].start_s",
  /// "q_position[1]"): the line is that of the deepest part the file holds. A field this mapping
  /// does not hold at all, and a message naming no field, get the mapping's line and path (in the
  /// top-level document the message is kept as it is: it is about no one key of this file). So each
  /// range is stated once, in validate(), and a file still names its line.
  [[noreturn]] void rethrow_at_field(const ConfigError& error, const std::string& where) const;
  /// Runs check(), which throws ConfigError "<where>: ..." on a bad value, and rethrows its error
  /// at the field's line (rethrow_at_field). For a validate() that takes more than `where`.
  template <class Check>
  void check_at(const std::string& where, const Check& check) const {
    try {
      check();
    } catch (const ConfigError& e) {
      rethrow_at_field(e, where);
    }
  }
  /// settings.validate(where), its error rethrown at the field's line: the reader reads values
  /// only, and every range lives in validate().
  template <class Settings>
  void validate_at(const Settings& settings, const std::string& where) const {
    check_at(where, [&] { settings.validate(where); });
  }

 private:
  YAML::Node get(const std::string& key) const;  // required: throws if missing
  double to_number(const std::string& key, const YAML::Node& n) const;

  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;   // keys read
  std::shared_ptr<std::set<std::string>> known_;  // keys asked about: read or tested with has()
};

}  // namespace mavmpc::detail
