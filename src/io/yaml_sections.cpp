#include "exploration/yaml_sections.hpp"

#include <fhdrl/core/error.hpp>

namespace fhdrl::yaml_sections {

YAML::Node load_file(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw FileError(path, "cannot read the " + what);
  } catch (const YAML::Exception& e) {
    throw FormatError(path, std::string("malformed YAML: ") + e.what());
  }
}

void apply(const YAML::Node& root, const std::map<std::string, Section>& sections, const std::string& path) {
  if (!root.IsMap()) throw FormatError(path, "expected a mapping of sections at the top level");
  for (const auto& section : root) {
    const auto name = section.first.as<std::string>();
    const auto table = sections.find(name);
    if (table == sections.end()) throw FormatError(path, "unknown section '" + name + "'");
    if (!section.second.IsMap()) throw FormatError(path, "section '" + name + "' must be a mapping");
    for (const auto& entry : section.second) {
      const auto key = entry.first.as<std::string>();
      const auto setter = table->second.find(key);
      if (setter == table->second.end()) throw FormatError(path, "unknown key '" + name + "." + key + "'");
      try {
        setter->second(entry.second);
      } catch (const YAML::Exception& e) {
        throw FormatError(path, "'" + name + "." + key + "' has the wrong type: " + e.what());
      } catch (const ParameterError& e) {
        throw FormatError(path, "bad value for '" + name + "." + key + "': " + e.what());
      }
    }
  }
}

}  // namespace fhdrl::yaml_sections
