#pragma once
// Module-private: the table-driven YAML loading that exploration_config.cpp and td3_training.cpp
// share. A file is a map of sections, each a map of keys; every key has a setter, so a typo is an
// error naming the file and `section.key` instead of a silently ignored line.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <string>

namespace fhdrl::yaml_sections {

using Setter = std::function<void(const YAML::Node&)>;
using Section = std::map<std::string, Setter>;

/// A setter that converts the node to the field's type.
template <typename T>
Setter set(T& field) {
  return [&field](const YAML::Node& node) { field = node.as<T>(); };
}

/// Parses `path`; FileError when it cannot be read (`what` names the file's role), FormatError for
/// bad YAML. A null node for an empty file.
YAML::Node load_file(const std::string& path, const std::string& what);

/// Applies every section of `root` (which must be a map) through `sections`. FormatError naming
/// `path` for an unknown section or key, a section that is not a map, a value of the wrong type,
/// or a ParameterError a setter throws.
void apply(const YAML::Node& root, const std::map<std::string, Section>& sections, const std::string& path);

}  // namespace fhdrl::yaml_sections
