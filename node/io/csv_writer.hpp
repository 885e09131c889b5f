#pragma once
// A buffered CSV writer for the logs: numbers in their shortest round-trip form, no locale.

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace disnode::node {

class CsvWriter {
 public:
  // Opens `path` for writing ("-" is standard output) and writes the header line. Throws
  // UsageError naming the path when it cannot be opened.
  CsvWriter(const std::filesystem::path& path, std::string_view header);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // Appends one field to the current row.
  void field(double value);
  void field(long long value);
  void field(int value) { field(static_cast<long long>(value)); }
  void field(unsigned value) { field(static_cast<long long>(value)); }
  void field(std::string_view text);
  // Appends free text, in double quotes (doubled inside) when it holds a comma, quote or newline.
  void field_text(std::string_view text);
  // Appends a time with exactly six decimals (UNIX time to the microsecond).
  void field_fixed6(double value);
  // Ends the row.
  void end_row();
  // Writes out what is buffered; throws RunError if the write fails.
  void flush();
  // Bytes written so far, header and buffered rows included.
  std::uint64_t bytes() const { return flushed_bytes_ + buffer_.size(); }

 private:
  void separator();

  std::FILE* file_ = nullptr;
  bool owns_file_ = false;
  std::string path_;
  std::string buffer_;
  std::uint64_t flushed_bytes_ = 0;
  bool row_started_ = false;
};

}  // namespace disnode::node
