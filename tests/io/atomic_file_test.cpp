#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/csv.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "scratch_dir.hpp"

namespace fhdrl {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir() { return test::fresh_dir("fhdrl_atomic"); }

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  return n;
}

TEST(AtomicFile, WritesReplacesAndLeavesNoTemporaries) {
  const fs::path dir = fresh_dir();
  const std::string path = (dir / "out.bin").string();
  const std::string binary("a\0b\r\n\xff", 6);
  write_file_atomically(path, binary);
  EXPECT_EQ(read_file(path), binary);
  ::chmod(path.c_str(), 0640);
  write_file_atomically(path, "second");
  EXPECT_EQ(read_file(path), "second");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);  // the replaced file's mode is kept
  write_file_atomically(path, "");
  EXPECT_EQ(read_file(path), "");
  EXPECT_EQ(entries(dir), 1u);
  fs::remove_all(dir);
}

TEST(AtomicFile, ErrorsNameThePath) {
  const fs::path dir = fresh_dir();
  const std::string missing_dir = (dir / "nope" / "x.txt").string();
  try {
    write_file_atomically(missing_dir, "x");
    ADD_FAILURE() << "no exception";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), missing_dir);
    EXPECT_NE(std::string(e.what()).find("nope/x.txt"), std::string::npos);
  }
  // Renaming a file over a non-empty directory fails after the temp file exists: it must be removed.
  fs::create_directories(dir / "occupied" / "child");
  EXPECT_THROW(write_file_atomically((dir / "occupied").string(), "x"), FileError);
  EXPECT_EQ(entries(dir), 1u);  // just "occupied"
  EXPECT_THROW(read_file((dir / "absent").string()), FileError);
  EXPECT_THROW(read_file(dir.string()), FileError);
  EXPECT_THROW(write_file_atomically("", "x"), FileError);
  fs::remove_all(dir);
}

TEST(Csv, EscapeQuotesOnlyWhenNeeded) {
  EXPECT_EQ(csv_escape("plain"), "plain");
  EXPECT_EQ(csv_escape(""), "");
  EXPECT_EQ(csv_escape("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_escape("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_escape("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_escape("cr\r"), "\"cr\r\"");
  EXPECT_EQ(csv_row({"method", "dist m", "a,b", ""}), "method,dist m,\"a,b\",\n");
  EXPECT_EQ(csv_row({}), "\n");
}

TEST(Csv, ParseHandlesQuotesLineBreaksAndEmptyFields) {
  const auto rows = parse_csv("a,b,c\n1,\"x,y\",\"q\"\"q\"\n,,\n\"multi\nline\",2\r\nlast,row");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"1", "x,y", "q\"q"}));
  EXPECT_EQ(rows[2], (std::vector<std::string>{"", "", ""}));
  EXPECT_EQ(rows[3], (std::vector<std::string>{"multi\nline", "2"}));
  EXPECT_EQ(rows[4], (std::vector<std::string>{"last", "row"}));
  EXPECT_TRUE(parse_csv("").empty());
  EXPECT_EQ(parse_csv("\"\"").size(), 1u);
  EXPECT_EQ(parse_csv("x\n").size(), 1u);
}

TEST(Csv, RoundTripOfAwkwardFields) {
  const std::vector<std::vector<std::string>> table = {
      {"id", "text", "empty"}, {"1", "comma, inside", ""}, {"2", "\"quoted\"", "line\nbreak"}, {"3", "\r\n", ","}};
  std::string text;
  for (const auto& row : table) text += csv_row(row);
  EXPECT_EQ(parse_csv(text), table);
}

TEST(Csv, MalformedTextIsFormatErrorWithLine) {
  try {
    parse_csv("a,b\n\"open\n");
    ADD_FAILURE() << "no exception";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_csv("\"a\"b,c\n"), FormatError);
}

}  // namespace
}  // namespace fhdrl
