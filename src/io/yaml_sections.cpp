#include "io/yaml_sections.hpp"

#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/io/atomic_file.hpp>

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

namespace {

// Where the quoted scalar opened at text[open] ends, or npos when the text ends first. Double
// quotes end at the first '"' not escaped by a backslash; single quotes at a '\'' not doubled.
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

// yaml-cpp reads a quote left open to the end of the file as a scalar holding the rest of the
// file; every quoted scalar's opening quote must therefore have its closing one.
void check_quotes(const YAML::Node& node, const std::string& text, const std::string& path) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      check_quotes(entry.first, text, path);
      check_quotes(entry.second, text, path);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) check_quotes(item, text, path);
  } else if (node.IsScalar()) {
    const int pos = node.Mark().pos;
    if (pos < 0 || static_cast<std::size_t>(pos) >= text.size()) return;
    const char c = text[static_cast<std::size_t>(pos)];
    if ((c == '"' || c == '\'') && closing_quote(text, static_cast<std::size_t>(pos)) == std::string::npos)
      throw FormatError(path, "malformed YAML at line " + std::to_string(node.Mark().line + 1) + ", column " +
                                  std::to_string(node.Mark().column + 1) + ": the quote " + std::string(1, c) +
                                  " is never closed");
  }
}

}  // namespace

YAML::Node load_text(const std::string& text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FormatError(path, "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  check_quotes(root, text, path);
  return root;
}

YAML::Node load_file(const std::string& path, const std::string& what) {
  if (std::filesystem::exists(path) && !std::filesystem::is_regular_file(path))
    throw FileError(path, "the " + what + " is not a regular file");
  std::string text;
  try {
    text = read_file(path);
  } catch (const FileError&) {
    throw FileError(path, "cannot read the " + what);
  }
  return load_text(text, path);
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
