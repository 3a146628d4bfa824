#pragma once
// Library-private (not installed): the table-driven YAML loading that every config loader
// shares. A file is a map of sections, each a map of keys; every key has a setter, so a typo is an
// error naming the file and `section.key` instead of a silently ignored line.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace fhdrl::yaml_sections {

using Setter = std::function<void(const YAML::Node&)>;
using Section = std::map<std::string, Setter>;

/// A setter that converts the node to the field's type.
template <typename T>
Setter set(T& field) {
  return [&field](const YAML::Node& node) { field = node.as<T>(); };
}

/// `value` as YAML that reads back to the same value: "%.17g" for doubles (.inf, -.inf, .nan for
/// the special values), "%.9g" for floats, true/false for bools, a flow sequence for vectors.
std::string scalar_text(double value);
std::string scalar_text(float value);
std::string scalar_text(int value);
std::string scalar_text(long value);
std::string scalar_text(unsigned long value);
std::string scalar_text(bool value);
std::string scalar_text(const std::string& value);
template <typename T>
std::string scalar_text(const std::vector<T>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + scalar_text(values[i]);
  return out + "]";
}

/// Every field of a config, each once, under its `section.key`: the table the loader applies and
/// the list a test compares a shipped YAML against, so a field cannot have a key in one and not
/// the other.
class FieldTable {
 public:
  /// A field read with node.as<T>() and shown with scalar_text().
  template <typename T>
  void add(const std::string& section, const std::string& key, T& field) {
    add_custom(section, key, set(field), [&field] { return scalar_text(field); });
  }
  /// An enum read and shown by name: `parse(name)` throws ParameterError for an unknown one,
  /// `name(value)` gives the text.
  template <typename E, typename Parse, typename Name>
  void add_enum(const std::string& section, const std::string& key, E& field, Parse parse, Name name) {
    add_custom(
        section, key, [&field, parse](const YAML::Node& n) { field = parse(n.as<std::string>()); },
        [&field, name] { return std::string(name(field)); });
  }
  /// A field with its own reader and text.
  void add_custom(const std::string& section, const std::string& key, Setter setter,
                  std::function<std::string()> text);

  const std::map<std::string, Section>& sections() const { return sections_; }
  /// ("section.key", value as YAML text) for every field, in the order added.
  std::vector<std::pair<std::string, std::string>> values() const;

 private:
  std::map<std::string, Section> sections_;
  std::vector<std::pair<std::string, std::function<std::string()>>> texts_;
};

/// Parses `text` read from `path`; FormatError naming `path` and the line for bad YAML, including a
/// quoted scalar whose closing quote is missing (which yaml-cpp alone accepts).
YAML::Node load_text(const std::string& text, const std::string& path);

/// Parses `path` (load_text of its bytes); FileError when it cannot be read (`what` names the
/// file's role), FormatError for bad YAML. A null node for an empty file.
YAML::Node load_file(const std::string& path, const std::string& what);

/// Applies every section of `root` (which must be a map) through `sections`. FormatError naming
/// `path` for an unknown section or key, a section that is not a map, a value of the wrong type,
/// or a ParameterError a setter throws.
void apply(const YAML::Node& root, const std::map<std::string, Section>& sections, const std::string& path);

}  // namespace fhdrl::yaml_sections
