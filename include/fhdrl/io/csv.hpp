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
