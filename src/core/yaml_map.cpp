#include "core/yaml_map.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>

#include "core/text_file.hpp"

namespace mavmpc::detail {
namespace {

std::string line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return "";
  return ":" + std::to_string(m.line + 1);
}

std::string kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      return "a scalar '" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Null:
      return "empty";
    default:
      return "undefined";
  }
}

// Edit distance, for "did you mean" hints on typos.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// A key of the mapping as text. YAML allows any node as a key (`? [a, b]: 1`, `? : 1`); mavmpc
// files only use words, so anything else is an error naming the line, not a yaml-cpp exception.
std::string key_text(const YAML::Node& key, const std::string& source) {
  if (key.IsScalar()) return key.Scalar();
  throw ConfigError(source + line_of(key) + ": a key must be a word, found " + kind_of(key));
}

// Where the quoted scalar that opens at text[open] ends (the index of its closing quote), or
// npos. Double quotes end at an unescaped '"'; single quotes at a ' not doubled ('').
std::size_t closing_quote(const std::string& text, std::size_t open) {
  const char quote = text[open];
  for (std::size_t i = open + 1; i < text.size(); ++i) {
    if (quote == '"' && text[i] == '\\') {
      ++i;
    } else if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;
      } else {
        return i;
      }
    }
  }
  return std::string::npos;
}

// yaml-cpp takes a quote that is never closed as a scalar running to the end of the file, which
// swallows every key after it ("'vehicle' is missing" at line 1): say where the quote opens.
void check_quotes_closed(const YAML::Node& node, const std::string& text,
                         const std::string& source) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      check_quotes_closed(kv.first, text, source);
      check_quotes_closed(kv.second, text, source);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) check_quotes_closed(item, text, source);
  } else if (node.IsScalar()) {
    const YAML::Mark m = node.Mark();
    if (m.pos < 0 || static_cast<std::size_t>(m.pos) >= text.size()) return;
    const std::size_t open = static_cast<std::size_t>(m.pos);
    if ((text[open] != '"' && text[open] != '\'') || node.Tag() != "!") return;
    if (closing_quote(text, open) == std::string::npos) {
      throw ConfigError(source + ":" + std::to_string(m.line + 1) + ": YAML syntax error: the " +
                        (text[open] == '"' ? "double" : "single") + " quote opened at column " +
                        std::to_string(m.column + 1) + " is never closed");
    }
  }
}

// YAML holds printable text only (YAML 1.2, 5.1): of the C0 controls only tab, line feed and
// carriage return. yaml-cpp 0.7 reads the others as it pleases (a NUL as the end of the text), so
// they are refused naming line and column before it reads the text.
void refuse_control_characters(const std::string& text, const std::string& source) {
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      line_start = i + 1;
    } else if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02x", static_cast<unsigned>(c));
      throw ConfigError(source + ":" + std::to_string(line) +
                        ": YAML syntax error: a control character (" + code + ") at column " +
                        std::to_string(i - line_start + 1) +
                        ": a YAML file holds printable text only (tabs and line ends aside)");
    }
  }
}

// What each YAML document of a file starts with: where, and whether it holds a node (a
// trailing '---' with nothing after it holds none).
class DocumentStarts : public YAML::EventHandler {
 public:
  YAML::Mark start;    // of the document last read
  YAML::Mark content;  // of its node, if it has one
  bool has_content = false;

  void OnDocumentStart(const YAML::Mark& mark) override {
    start = mark;
    has_content = false;
    depth_ = 0;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}  // an empty document holds none
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node_at(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node_at(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node_at(mark);
    ++depth_;
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node_at(mark);
    ++depth_;
  }
  void OnMapEnd() override { --depth_; }

 private:
  void node_at(const YAML::Mark& mark) {
    if (depth_ != 0) return;  // only the document's own node counts
    content = mark;
    has_content = true;
  }
  int depth_ = 0;
};

// A mavmpc file is one YAML document; this reads its documents one by one and refuses a second
// one that holds anything (YAML::Load would read the first and ignore the rest unseen).
//
// It reads them with yaml-cpp's event parser rather than YAML::LoadAll because LoadAll in
// yaml-cpp 0.7 (Debian 12's) never returns when a token cannot start a node where the parser
// stands (",", "- a\n,", "! a\n? b", ...: jbeder/yaml-cpp#1040, fixed after 0.7 by #1319): the
// parser hands out an empty document without reading the token, again and again, with no end
// (scripts/fuzz.sh found seven such inputs). A document that starts where the one before it did is
// that token: it is refused with its line and column, whatever the token is.
void check_one_document(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts document;
  int previous_start = -1;
  for (int count = 1; parser.HandleNextDocument(document); ++count) {
    const YAML::Mark& at = document.start;
    if (at.pos == previous_start) {
      const auto pos = static_cast<std::size_t>(at.pos);
      const auto c = pos < text.size() ? static_cast<unsigned char>(text[pos]) : 0;
      char what[16];
      std::snprintf(what, sizeof what, c >= 0x20 && c < 0x7f ? "'%c'" : "byte 0x%02x",
                    static_cast<unsigned>(c));
      throw ConfigError(source + ":" + std::to_string(at.line + 1) + ": YAML syntax error: " +
                        (pos < text.size() ? std::string(what) : std::string("the end")) +
                        " at column " + std::to_string(at.column + 1) +
                        " cannot start a value here");
    }
    previous_start = at.pos;
    if (count > 1 && document.has_content) {
      throw ConfigError(source + ":" + std::to_string(document.content.line + 1) +
                        ": a second YAML document (after '---'): a mavmpc file is one document; "
                        "remove the '---' or put the second document in a file of its own");
    }
  }
}

}  // namespace

YamlMap::YamlMap(const YAML::Node& node, std::string source, std::string path)
    : node_(node),
      source_(std::move(source)),
      path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()),
      known_(std::make_shared<std::set<std::string>>()) {
  if (!node_.IsMap()) {
    throw ConfigError(source_ + line_of(node_) + ": " +
                      (path_.empty() ? std::string("document") : "'" + path_ + "'") +
                      " must be a mapping of keys to values, found " + kind_of(node_));
  }
  // yaml-cpp keeps the first of two equal keys and drops the second without a word.
  std::map<std::string, int> first_line;
  for (const auto& kv : node_) {
    const std::string k = key_text(kv.first, source_);
    const int line = kv.first.Mark().line + 1;
    const auto [it, inserted] = first_line.emplace(k, line);
    if (!inserted) {
      throw ConfigError(source_ + ":" + std::to_string(line) + ": duplicate key '" + full_key(k) +
                        "': already given on line " + std::to_string(it->second) +
                        "; give each key once");
    }
  }
}

YamlMap YamlMap::parse(const std::string& text, const std::string& source) {
  refuse_control_characters(text, source);
  YAML::Node root;
  try {
    check_one_document(text, source);
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) +
                      ": YAML syntax error: " + e.msg);
  }
  check_quotes_closed(root, text, source);
  return YamlMap(root, source);
}

YamlMap YamlMap::load_file(const std::string& path) {
  return parse(read_text_file(path, "file"), path);
}

std::string YamlMap::full_key(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string YamlMap::where(const std::string& key) const {
  const YAML::Node n = node_[key];
  return source_ + (n ? line_of(n) : line_of(node_)) + ": '" + full_key(key) + "'";
}

void YamlMap::fail(const std::string& key, const std::string& message) const {
  throw ConfigError(where(key) + " " + message);
}

namespace {

// The node a field path of validate() names ("limits.roll_max_deg", "gusts[1].start_s",
// "position_p[x]"), as deep as the file holds it; `found` counts the path's parts found.
YAML::Node deepest_node(const YAML::Node& node, const std::string& path, int* found) {
  const std::size_t dot = path.find('.');
  const std::string part = path.substr(0, dot);
  const std::size_t bracket = part.find('[');
  if (!node.IsMap()) return node;
  const YAML::Node child = node[part.substr(0, bracket)];
  if (!child.IsDefined() || child.IsNull()) return node;
  ++*found;
  if (bracket != std::string::npos && child.IsSequence()) {
    const std::string index = part.substr(bracket + 1, part.find(']') - bracket - 1);
    const bool numeric =
        !index.empty() && index.find_first_not_of("0123456789") == std::string::npos;
    if (numeric && std::stoul(index) < child.size()) {
      const YAML::Node element = child[std::stoul(index)];
      if (dot == std::string::npos) return element;
      return deepest_node(element, path.substr(dot + 1), found);
    }
    return child;
  }
  if (dot == std::string::npos) return child;
  return deepest_node(child, path.substr(dot + 1), found);
}

}  // namespace

void YamlMap::rethrow_at_field(const ConfigError& error, const std::string& where) const {
  const std::string message = error.what();
  const std::string head = where + ": ";
  if (message.compare(0, head.size(), head) != 0) {
    if (path_.empty()) throw error;
    throw ConfigError(source_ + line_of(node_) + ": '" + path_ + "': " + message);
  }
  const std::string rest = message.substr(head.size());
  const std::size_t close = rest.find('\'', 1);
  if (rest.empty() || rest[0] != '\'' || close == std::string::npos) {
    // A rule over several fields, or none: the mapping's line and path.
    if (path_.empty()) throw error;
    throw ConfigError(source_ + line_of(node_) + ": '" + path_ + "': " + rest);
  }
  const std::string field = rest.substr(1, close - 1);
  int found = 0;
  const YAML::Node n = deepest_node(node_, field, &found);
  if (found == 0 && path_.empty()) throw error;
  throw ConfigError(source_ + line_of(n) + ": '" + full_key(field) + "'" + rest.substr(close + 1));
}

bool YamlMap::has(const std::string& key) const {
  known_->insert(key);
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

std::vector<std::string> YamlMap::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(key_text(kv.first, source_));
  return out;
}

YAML::Node YamlMap::get(const std::string& key) const {
  used_->insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) {
    std::string hint;
    for (const auto& kv : node_) {
      const std::string k = key_text(kv.first, source_);
      if (k != key && edit_distance(k, key) <= 2) {
        hint = "; found unknown key '" + k + "' on line " +
               std::to_string(kv.first.Mark().line + 1) + ": a typo?";
        break;
      }
    }
    throw ConfigError(source_ + line_of(node_) + ": missing required key '" + full_key(key) + "'" +
                      hint);
  }
  return n;
}

double YamlMap::to_number(const std::string& key, const YAML::Node& n) const {
  if (!n.IsScalar()) fail(key, "must be a number, found " + kind_of(n));
  const std::string& s = n.Scalar();
  std::size_t pos = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos == 0 || pos != s.size()) fail(key, "= '" + s + "': must be a number");
  if (!std::isfinite(v)) fail(key, "= '" + s + "': must be finite");
  return v;
}

double YamlMap::number(const std::string& key, const Range& range) const {
  const double v = to_number(key, get(key));
  if (!range.contains(v)) fail(key, "= " + format_number(v) + ": must be " + range.describe());
  return v;
}

double YamlMap::number_or(const std::string& key, double fallback, const Range& range) const {
  used_->insert(key);
  return has(key) ? number(key, range) : fallback;
}

double YamlMap::angle_deg(const std::string& key, const Range& range_deg) const {
  return number(key, range_deg) * kPi / 180.0;
}

double YamlMap::angle_deg_or(const std::string& key, double fallback_rad,
                             const Range& range_deg) const {
  used_->insert(key);
  return has(key) ? angle_deg(key, range_deg) : fallback_rad;
}

int YamlMap::integer(const std::string& key, int min, int max) const {
  const YAML::Node n = get(key);
  const double v = to_number(key, n);
  if (std::floor(v) != v) fail(key, "= " + n.Scalar() + ": must be a whole number");
  if (v < min || v > max) {
    fail(key, "= " + n.Scalar() + ": must be in [" + std::to_string(min) + ", " +
                  std::to_string(max) + "]");
  }
  return static_cast<int>(v);
}

int YamlMap::integer_or(const std::string& key, int fallback, int min, int max) const {
  used_->insert(key);
  return has(key) ? integer(key, min, max) : fallback;
}

bool YamlMap::boolean(const std::string& key) const {
  const YAML::Node n = get(key);
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  }
  fail(key, "must be true or false, found " + kind_of(n));
}

bool YamlMap::boolean_or(const std::string& key, bool fallback) const {
  used_->insert(key);
  return has(key) ? boolean(key) : fallback;
}

std::string YamlMap::text(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsScalar()) fail(key, "must be text, found " + kind_of(n));
  return n.Scalar();
}

std::string YamlMap::text_or(const std::string& key, const std::string& fallback) const {
  used_->insert(key);
  return has(key) ? text(key) : fallback;
}

std::string YamlMap::choice(const std::string& key, const std::vector<std::string>& allowed) const {
  const std::string v = text(key);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "= '" + v + "': must be one of " + list);
}

std::string YamlMap::choice_or(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& allowed) const {
  used_->insert(key);
  return has(key) ? choice(key, allowed) : fallback;
}

std::vector<double> YamlMap::numbers(const std::string& key, std::size_t min_count,
                                     std::size_t max_count, const Range& range) const {
  const YAML::Node n = get(key);
  if (!n.IsSequence()) fail(key, "must be a list of numbers, found " + kind_of(n));
  if (n.size() < min_count || n.size() > max_count) {
    fail(key, "has " + std::to_string(n.size()) + " entries: must have " +
                  (min_count == max_count
                       ? std::to_string(min_count)
                       : std::to_string(min_count) + " to " + std::to_string(max_count)));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double v = to_number(key, n[i]);
    if (!range.contains(v)) {
      fail(key,
           "[" + std::to_string(i) + "] = " + format_number(v) + ": must be " + range.describe());
    }
    out.push_back(v);
  }
  return out;
}

Vec3 YamlMap::vec3(const std::string& key, const Range& range) const {
  const auto v = numbers(key, 3, 3, range);
  return Vec3(v[0], v[1], v[2]);
}

Vec3 YamlMap::vec3_or(const std::string& key, const Vec3& fallback, const Range& range) const {
  used_->insert(key);
  return has(key) ? vec3(key, range) : fallback;
}

YamlMap YamlMap::map(const std::string& key) const {
  return YamlMap(get(key), source_, full_key(key));
}

std::vector<YamlMap> YamlMap::maps(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsSequence()) fail(key, "must be a list, found " + kind_of(n));
  std::vector<YamlMap> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.emplace_back(n[i], source_, full_key(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

YAML::Node YamlMap::raw(const std::string& key) const { return get(key); }

void YamlMap::finish() const {
  for (const auto& kv : node_) {
    const std::string k = key_text(kv.first, source_);
    if (used_->count(k) == 0) {
      std::set<std::string> accepted = *known_;
      accepted.insert(used_->begin(), used_->end());
      std::string allowed;
      for (const auto& u : accepted) allowed += (allowed.empty() ? "" : ", ") + u;
      throw ConfigError(source_ + line_of(kv.first) + ": unknown key '" + full_key(k) +
                        "'; allowed here: " + allowed);
    }
  }
}

}  // namespace mavmpc::detail
