#include "io/yaml_sections.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>

#include <cmath>
#include <filesystem>

namespace fhdrl::yaml_sections {

std::string scalar_text(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  return format_general(value, 17);
}
std::string scalar_text(float value) { return format_general(value, 9); }
std::string scalar_text(int value) { return std::to_string(value); }
std::string scalar_text(long value) { return std::to_string(value); }
std::string scalar_text(unsigned long value) { return std::to_string(value); }
std::string scalar_text(bool value) { return value ? "true" : "false"; }
std::string scalar_text(const std::string& value) { return value; }

void FieldTable::add_custom(const std::string& section, const std::string& key, Setter setter,
                            std::function<std::string()> text) {
  const bool inserted = sections_[section].emplace(key, std::move(setter)).second;
  if (!inserted) throw Error("FieldTable: " + section + "." + key + " added twice");
  texts_.emplace_back(section + "." + key, std::move(text));
}

std::vector<std::pair<std::string, std::string>> FieldTable::values() const {
  std::vector<std::pair<std::string, std::string>> out;
  out.reserve(texts_.size());
  for (const auto& [name, text] : texts_) out.emplace_back(name, text());
  return out;
}

YAML::Node load_file(const std::string& path, const std::string& what) {
  if (std::filesystem::exists(path) && !std::filesystem::is_regular_file(path))
    throw FileError(path, "the " + what + " is not a regular file");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw FileError(path, "cannot read the " + what);
  } catch (const YAML::Exception& e) {
    throw FormatError(path, std::string("malformed YAML: ") + e.what());
  }
}

namespace {

// Keys are plain names; a complex key ("? [a, b]") or a null one is a format error, not a crash.
std::string key_name(const YAML::Node& key, const std::string& path) {
  if (!key.IsScalar())
    throw FormatError(path, "line " + std::to_string(key.Mark().line + 1) + ": keys must be plain names");
  return key.Scalar();
}

// One section's keys; a key whose value is a mapping is the nested section `name.key`.
void apply_section(const std::string& name, const YAML::Node& node, const std::map<std::string, Section>& sections,
                   const std::string& path) {
  const auto table = sections.find(name);
  if (table == sections.end()) throw FormatError(path, "unknown section '" + name + "'");
  if (!node.IsMap()) throw FormatError(path, "section '" + name + "' must be a mapping");
  for (const auto& entry : node) {
    const auto key = key_name(entry.first, path);
    const auto setter = table->second.find(key);
    if (setter == table->second.end()) {
      if (sections.count(name + "." + key)) {
        apply_section(name + "." + key, entry.second, sections, path);
        continue;
      }
      throw FormatError(path, "unknown key '" + name + "." + key + "'");
    }
    try {
      setter->second(entry.second);
    } catch (const YAML::Exception& e) {
      throw FormatError(path, "'" + name + "." + key + "' has the wrong type: " + e.what());
    } catch (const ParameterError& e) {
      throw FormatError(path, "bad value for '" + name + "." + key + "': " + e.what());
    }
  }
}

}  // namespace

void apply(const YAML::Node& root, const std::map<std::string, Section>& sections, const std::string& path) {
  if (!root.IsMap()) throw FormatError(path, "expected a mapping of sections at the top level");
  for (const auto& section : root) {
    const auto name = key_name(section.first, path);
    if (name.find('.') != std::string::npos || !sections.count(name))
      throw FormatError(path, "unknown section '" + name + "'");
    apply_section(name, section.second, sections, path);
  }
}

}  // namespace fhdrl::yaml_sections
