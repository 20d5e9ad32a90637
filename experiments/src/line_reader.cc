#include "graspq/experiments/line_reader.h"

#include "graspq/common/error.h"

namespace graspq::experiments {

LineReader::LineReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  GRASPQ_THROW_UNLESS(in_.good(), "cannot open '", path, "' for reading");
}

bool LineReader::Next(std::string* line) {
  line->clear();
  if (!std::getline(in_, *line)) {
    GRASPQ_THROW_UNLESS(!in_.bad(), "error while reading '", path_, "'");
    return false;
  }
  unterminated_ = in_.eof();
  end_offset_ += line->size() + (unterminated_ ? 0 : 1);
  if (!line->empty() && line->back() == '\r') line->pop_back();
  ++line_number_;
  return true;
}

}  // namespace graspq::experiments
