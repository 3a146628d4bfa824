#include <fhdrl/core/error.hpp>
#include <fhdrl/io/csv.hpp>

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fhdrl {

std::string csv_escape(std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(field);
  std::string out;
  out.reserve(field.size() + 2);
  out.push_back('"');
  for (char c : field) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

std::string csv_row(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) out.push_back(',');
    out += csv_escape(fields[i]);
  }
  out.push_back('\n');
  return out;
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  std::size_t line = 1;
  std::size_t i = 0;
  const std::size_t n = text.size();
  auto end_row = [&] {
    row.push_back(std::move(field));
    field.clear();
    rows.push_back(std::move(row));
    row.clear();
  };
  while (i < n) {
    if (text[i] == '"') {
      const std::size_t quote_line = line;
      ++i;
      for (;;) {
        if (i >= n) throw FormatError("<csv>", "line " + std::to_string(quote_line) + ": unterminated quoted field");
        if (text[i] == '"') {
          if (i + 1 < n && text[i + 1] == '"') {
            field.push_back('"');
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        if (text[i] == '\n') ++line;
        field.push_back(text[i++]);
      }
      if (i < n && text[i] != ',' && text[i] != '\n' && text[i] != '\r')
        throw FormatError("<csv>", "line " + std::to_string(line) + ": text after a closing quote");
    }
    if (i >= n) break;
    const char c = text[i];
    if (c == ',') {
      row.push_back(std::move(field));
      field.clear();
      ++i;
    } else if (c == '\n' || c == '\r') {
      end_row();
      ++line;
      i += (c == '\r' && i + 1 < n && text[i + 1] == '\n') ? 2 : 1;
    } else {
      field.push_back(c);
      ++i;
    }
  }
  // A last line without a line break still forms a row; a text ending in a break adds none.
  if (!field.empty() || !row.empty() || (n > 0 && text[n - 1] == '"')) end_row();
  return rows;
}

}  // namespace fhdrl

namespace fhdrl {

CsvLog::CsvLog(std::string path, const std::vector<std::string>& header, bool append) : path_(std::move(path)) {
  struct stat info {};
  if (::stat(path_.c_str(), &info) == 0 && !S_ISREG(info.st_mode))
    throw FileError(path_, "is not a regular file, so it cannot hold a CSV log");
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (append ? 0 : O_TRUNC), 0666);
  if (fd_ < 0) throw FileError(path_, std::string("cannot open the log for writing: ") + std::strerror(errno));
  struct stat opened {};
  if (::fstat(fd_, &opened) != 0 || opened.st_size == 0) write(csv_row(header));
}

CsvLog::~CsvLog() {
  if (fd_ >= 0) ::close(fd_);
}

CsvLog::CsvLog(CsvLog&& other) noexcept : path_(std::move(other.path_)), fd_(other.fd_) { other.fd_ = -1; }

CsvLog& CsvLog::operator=(CsvLog&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void CsvLog::add(const std::vector<std::string>& fields) { write(csv_row(fields)); }

void CsvLog::write(const std::string& text) {
  if (fd_ < 0) throw FileError(path_, "the log is not open");
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw FileError(path_, std::string("cannot append to the log: ") + std::strerror(errno));
    data += n;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace fhdrl
