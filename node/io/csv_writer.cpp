#include "node/io/csv_writer.hpp"

#include <cerrno>
#include <cstring>

#include "dynamics/error.hpp"
#include "node/io/usage_error.hpp"

namespace disnode::node {

namespace {
constexpr std::size_t kFlushBytes = 1 << 16;
}

CsvWriter::CsvWriter(const std::filesystem::path& path, std::string_view header)
    : path_(path.string()) {
  if (path_ == "-") {
    file_ = stdout;
  } else {
    file_ = std::fopen(path_.c_str(), "wb");
    if (file_ == nullptr) {
      throw UsageError(path_ + ": cannot write: " + std::strerror(errno));
    }
    owns_file_ = true;
  }
  buffer_.reserve(kFlushBytes + 4096);
  buffer_.append(header);
  buffer_.push_back('\n');
}

CsvWriter::~CsvWriter() {
  if (file_ == nullptr) return;
  std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
  if (owns_file_) {
    std::fclose(file_);
  } else {
    std::fflush(file_);
  }
}

void CsvWriter::separator() {
  if (row_started_) buffer_.push_back(',');
  row_started_ = true;
}

void CsvWriter::field(double value) {
  separator();
  char text[32];
  auto [end, ec] = std::to_chars(text, text + sizeof text, value);
  buffer_.append(text, end);
}

void CsvWriter::field(long long value) {
  separator();
  char text[24];
  auto [end, ec] = std::to_chars(text, text + sizeof text, value);
  buffer_.append(text, end);
}

void CsvWriter::field(std::string_view text) {
  separator();
  buffer_.append(text);
}

void CsvWriter::field_text(std::string_view text) {
  if (text.find_first_of(",\"\n") == std::string_view::npos) return field(text);
  separator();
  buffer_ += '"';
  for (char c : text) {
    buffer_ += c;
    if (c == '"') buffer_ += '"';
  }
  buffer_ += '"';
}

void CsvWriter::field_fixed6(double value) {
  separator();
  char text[40];
  auto [end, ec] = std::to_chars(text, text + sizeof text, value, std::chars_format::fixed, 6);
  buffer_.append(text, end);
}

void CsvWriter::end_row() {
  buffer_.push_back('\n');
  row_started_ = false;
  if (buffer_.size() >= kFlushBytes) flush();
}

void CsvWriter::flush() {
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size() ||
      std::fflush(file_) != 0) {
    throw RunError(path_ + ": write failed: " + std::strerror(errno));
  }
  flushed_bytes_ += buffer_.size();
  buffer_.clear();
}

}  // namespace disnode::node
