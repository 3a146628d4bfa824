#pragma once
/// Minimal RFC 4180 CSV: fields separated by ',', rows by "\n" (a "\r\n" is accepted on input);
/// a field holding ',', '"', '\r' or '\n' is quoted and its quotes doubled.
#include <string>
#include <string_view>
#include <vector>

namespace fhdrl {

/// One field, quoted only when it has to be.
std::string csv_escape(std::string_view field);
/// One row of escaped fields joined by ',' and terminated by "\n".
std::string csv_row(const std::vector<std::string>& fields);
/// Parses a whole CSV text into rows of unescaped fields. A final line break is optional; an empty
/// text gives no rows. Throws FormatError (path "<csv>") naming the line of an unterminated quote
/// or of text after a closing quote.
std::vector<std::vector<std::string>> parse_csv(const std::string& text);

}  // namespace fhdrl

namespace fhdrl {

/// A CSV log that a kill cannot empty: the header and every row go to the file (one write(2) each,
/// no user-space buffer) as they are added, so a killed run keeps every row it reported.
class CsvLog {
 public:
  CsvLog() = default;
  /// Opens the log at `path`. With `append` an existing log is continued and the header is written
  /// only when the file is missing or empty (a resumed run keeps the header and the rows before
  /// it, once); without, the file is replaced by the header alone. Throws FileError naming the path.
  CsvLog(std::string path, const std::vector<std::string>& header, bool append);
  ~CsvLog();
  CsvLog(CsvLog&& other) noexcept;
  CsvLog& operator=(CsvLog&& other) noexcept;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  /// Appends one row (csv_row of `fields`); throws FileError naming the path when it cannot.
  void add(const std::vector<std::string>& fields);
  const std::string& path() const { return path_; }

 private:
  void write(const std::string& text);
  std::string path_;
  int fd_ = -1;
};

}  // namespace fhdrl
