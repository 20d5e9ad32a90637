#pragma once
/// \file
/// Line-by-line reading of a text file (JSON Lines input of `graspq rank`, scored streams), one line in
/// memory at a time, with 1-based line numbers for error messages.

#include <cstddef>
#include <fstream>
#include <string>

namespace graspq::experiments {

/// Reads `path` one line at a time. Line ends are "\n" or "\r\n" (the "\r" is dropped).
class LineReader {
 public:
  /// Opens `path`. Throws InputError naming the path if it cannot be opened.
  explicit LineReader(const std::string& path);

  /// Reads the next line into `*line` (without its line end) and returns true; false at end of file.
  /// Throws InputError naming the path on a read error.
  bool Next(std::string* line);

  /// 1-based number of the line last returned by Next (0 before the first).
  std::size_t line_number() const { return line_number_; }
  /// True if the line last returned had no line end (the file's last line, possibly truncated).
  bool last_line_unterminated() const { return unterminated_; }
  /// Byte offset just past the line last returned (including its line end).
  std::size_t end_offset() const { return end_offset_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::size_t line_number_ = 0;
  std::size_t end_offset_ = 0;
  bool unterminated_ = false;
};

}  // namespace graspq::experiments
