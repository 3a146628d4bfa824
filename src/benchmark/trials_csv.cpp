#include <fhdrl/benchmark/trials_csv.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/csv.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

std::string number_field(double v) { return format_general(v, 10); }

std::vector<std::string> row_fields(const TrialRow& r) {
  return {r.map,
          r.method,
          std::to_string(r.seed),
          r.failed ? "failed" : "ok",
          r.completed ? "1" : "0",
          number_field(r.time_s),
          number_field(r.distance_m),
          number_field(r.exploration_rate),
          std::to_string(r.collisions),
          std::to_string(r.goals),
          std::to_string(r.blacklisted),
          std::to_string(r.recoveries),
          number_field(r.wall_s),
          r.selector,
          r.controller,
          r.end_reason,
          r.error,
          r.map_path,
          std::to_string(r.dynamic_collisions)};
}

// Index of wall_s and map_path in row_fields: the two fields a rerun need not reproduce.
constexpr std::size_t kWallField = 12;
constexpr std::size_t kMapPathField = 17;

std::string key_text(const TrialRow& r) { return r.map + "/" + r.method + "/seed " + std::to_string(r.seed); }

std::string errno_text() { return std::strerror(errno); }

double to_double(const std::string& s, const std::string& path, std::size_t line, const std::string& column) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw FormatError(path, "line " + std::to_string(line) + ": column " + column + ": expected a number, got '" + s + "'");
}

// The text up to its last line break: a last line without one is a write cut short.
std::string whole_lines(const std::string& text) {
  const auto cut = text.find_last_of('\n');
  return text.substr(0, cut == std::string::npos ? 0 : cut + 1);
}

// One complete line of trials.csv, its fields found through the header's column indices.
class RowReader {
 public:
  RowReader(const std::map<std::string, std::size_t>& columns, const std::vector<std::string>& fields,
            const std::string& path, std::size_t line)
      : columns_(columns), fields_(fields), path_(path), line_(line) {}

  std::string text(const std::string& column) const {
    const auto it = columns_.find(column);
    return it == columns_.end() ? std::string() : fields_[it->second];
  }
  double number(const std::string& column) const { return to_double(text(column), path_, line_, column); }
  bool has(const std::string& column) const { return columns_.count(column) > 0; }

  TrialRow row() const {
    TrialRow r;
    r.map = text("map");
    r.method = text("method");
    r.seed = static_cast<std::uint64_t>(number("seed"));
    r.map_path = text("map_path");
    r.selector = text("selector");
    r.controller = text("controller");
    const std::string status = text("status");
    if (status != "ok" && status != "failed")
      throw FormatError(path_, "line " + std::to_string(line_) + ": status must be ok or failed, got '" + status + "'");
    r.failed = status == "failed";
    r.completed = text("completed") == "1";
    r.end_reason = text("end_reason");
    r.time_s = number("time_s");
    r.distance_m = number("distance_m");
    r.exploration_rate = number("exploration_rate");
    r.collisions = static_cast<int>(number("collisions"));
    r.goals = static_cast<int>(number("goals"));
    r.blacklisted = static_cast<int>(number("blacklisted"));
    if (has("recoveries")) r.recoveries = static_cast<int>(number("recoveries"));
    if (has("dynamic_collisions")) r.dynamic_collisions = static_cast<int>(number("dynamic_collisions"));
    r.wall_s = number("wall_s");
    r.error = text("error");
    return r;
  }

 private:
  const std::map<std::string, std::size_t>& columns_;
  const std::vector<std::string>& fields_;
  const std::string& path_;
  std::size_t line_;
};

std::map<std::string, std::size_t> header_columns(const std::vector<std::string>& header, const std::string& path) {
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* required : {"map", "method", "seed", "status", "completed", "time_s", "distance_m", "exploration_rate",
                               "collisions", "goals", "blacklisted", "wall_s"})
    if (!col.count(required)) throw FormatError(path, std::string("header lacks the column '") + required + "'");
  return col;
}

// Cuts a torn last line off the open file and rewrites a file of another version's column order in
// this one's; returns the file's size afterwards.
off_t repair_trials_file(int& fd, const std::string& path, off_t size) {
  if (size == 0) return 0;
  const std::string text = read_file(path);
  if (text.back() != '\n') {
    const off_t keep = static_cast<off_t>(whole_lines(text).size());
    if (::ftruncate(fd, keep) != 0) throw FileError(path, "cannot cut a torn last line: " + errno_text());
    if (keep == 0) size = 0;
  }
  // Rows are appended in this version's column order; a file from another version is rewritten
  // in it first (read by column name), so old and new rows never share a file in two layouts.
  const std::string header = trial_csv_header();
  if (size > 0 && text.compare(0, header.size(), header) != 0) {
    const std::vector<TrialRow> rows = parse_trials_csv(text, path);
    ::close(fd);
    fd = -1;
    write_trials_csv(path, rows);
    fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
    if (fd < 0) throw FileError(path, "cannot reopen for appending: " + errno_text());
  }
  return size;
}

}  // namespace

TrialKey trial_key(const TrialRow& row) { return {row.map, row.method, row.seed}; }

std::vector<std::string> trial_csv_columns() {
  return {"map",        "method", "seed",     "status",     "completed", "time_s",     "distance_m",
          "exploration_rate", "collisions", "goals", "blacklisted", "recoveries", "wall_s", "selector",
          "controller", "end_reason", "error", "map_path", "dynamic_collisions"};
}

std::string trial_csv_header() { return csv_row(trial_csv_columns()); }
std::string trial_csv_line(const TrialRow& row) { return csv_row(row_fields(row)); }

bool same_outcome(const TrialRow& a, const TrialRow& b) {
  auto fa = row_fields(a), fb = row_fields(b);
  for (std::size_t i = 0; i < fa.size(); ++i)
    if (i != kWallField && i != kMapPathField && fa[i] != fb[i]) return false;
  return true;
}

std::vector<TrialRow> parse_trials_csv(const std::string& text, const std::string& path, int* torn) {
  const bool cut_short = !text.empty() && text.back() != '\n';
  if (torn) *torn = cut_short ? 1 : 0;
  std::vector<std::vector<std::string>> table;
  try {
    table = parse_csv(cut_short ? whole_lines(text) : text);
  } catch (const FormatError& e) {
    throw FormatError(path, e.what());
  }
  std::vector<TrialRow> rows;
  if (table.empty()) return rows;
  const std::map<std::string, std::size_t> col = header_columns(table[0], path);
  for (std::size_t li = 1; li < table.size(); ++li) {
    const auto& f = table[li];
    const std::size_t line = li + 1;
    if (f.size() == 1 && f[0].empty()) continue;
    if (f.size() != table[0].size())
      throw FormatError(path, "line " + std::to_string(line) + ": expected " + std::to_string(table[0].size()) +
                                  " fields, got " + std::to_string(f.size()));
    rows.push_back(RowReader(col, f, path, line).row());
  }
  return rows;
}

std::vector<TrialRow> read_trials_csv(const std::string& path, int* torn) {
  if (torn) *torn = 0;
  if (!fs::exists(path)) return {};
  return parse_trials_csv(read_file(path), path, torn);
}

void write_trials_csv(const std::string& path, const std::vector<TrialRow>& rows) {
  std::string text = trial_csv_header();
  for (const TrialRow& r : rows) text += trial_csv_line(r);
  write_file_atomically(path, text);
}

TrialsCsvWriter::TrialsCsvWriter(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FileError(path, "cannot open for appending: " + errno_text());
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw FileError(path, "cannot stat: " + errno_text());
  if (repair_trials_file(fd_, path, st.st_size) == 0) {
    const std::string header = trial_csv_header();
    if (::write(fd_, header.data(), header.size()) != static_cast<ssize_t>(header.size()))
      throw FileError(path, "cannot write the header: " + errno_text());
  }
}

TrialsCsvWriter::~TrialsCsvWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void TrialsCsvWriter::append(const TrialRow& row) {
  const std::string line = trial_csv_line(row);
  std::lock_guard<std::mutex> lock(mutex_);
  // One write(2) of the whole line with O_APPEND: a crash leaves it complete or absent (a partial
  // write on a full disk is the torn tail the next open repairs).
  const ssize_t n = ::write(fd_, line.data(), line.size());
  if (n != static_cast<ssize_t>(line.size())) throw FileError(path_, "cannot append a row: " + errno_text());
}

namespace {

// Each key's row and the directory it came from; a key in two directories must agree.
std::map<TrialKey, std::pair<TrialRow, std::string>> union_of_runs(const std::vector<std::string>& dirs) {
  std::map<TrialKey, std::pair<TrialRow, std::string>> merged;
  for (const std::string& dir : dirs) {
    const std::string csv = dir + "/trials.csv";
    if (!fs::exists(csv)) throw FileError(csv, "no trials.csv in a directory to merge");
    for (TrialRow& r : read_trials_csv(csv)) {
      const TrialKey key = trial_key(r);
      auto it = merged.find(key);
      if (it == merged.end()) {
        merged.emplace(key, std::make_pair(std::move(r), dir));
      } else if (!same_outcome(it->second.first, r)) {
        throw ParameterError("--merge", "trial " + key_text(r) + " differs between " + it->second.second + " and " + dir);
      }
    }
  }
  return merged;
}

void copy_trial_dir(const TrialRow& r, const std::string& from_dir, const std::string& out_dir) {
  const std::string from = trial_dir(from_dir, r.map, r.method, r.seed);
  const std::string to = trial_dir(out_dir, r.map, r.method, r.seed);
  if (!fs::exists(from) || fs::weakly_canonical(from) == fs::weakly_canonical(to)) return;
  std::error_code ec;
  fs::create_directories(to);
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
  if (ec) throw FileError(to, "cannot copy the trial directory from " + from + ": " + ec.message());
}

}  // namespace

std::vector<TrialRow> merge_benchmark_dirs(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw ParameterError("--merge", "needs at least one directory");
  const auto merged = union_of_runs(dirs);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw FileError(out_dir, "cannot create the directory: " + ec.message());
  std::vector<TrialRow> rows;
  for (const auto& [key, entry] : merged) {
    copy_trial_dir(entry.first, entry.second, out_dir);
    rows.push_back(entry.first);
  }
  write_trials_csv(out_dir + "/trials.csv", rows);
  return rows;
}

}  // namespace fhdrl
