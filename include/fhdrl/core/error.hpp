#pragma once
/// Typed errors for bad input: every message names the file, field or value at fault.
#include <stdexcept>
#include <string>

namespace fhdrl {

/// Base of every error fhdrl throws for bad files, bad parameters or impossible requests.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file is missing, unreadable or cannot be written. The message starts with the path.
class FileError : public Error {
 public:
  FileError(const std::string& path, const std::string& what) : Error(path + ": " + what), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// A file exists but its content is malformed (bad YAML field, truncated image, bad tensor).
class FormatError : public FileError {
 public:
  using FileError::FileError;
};

/// A configuration field or argument is out of range. The message names the field and the value.
class ParameterError : public Error {
 public:
  ParameterError(const std::string& field, const std::string& what) : Error(field + ": " + what), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// Throws ParameterError(field, "must be <expected>, got <value>") unless ok holds.
void require(bool ok, const std::string& field, const std::string& expected, double value);

}  // namespace fhdrl
