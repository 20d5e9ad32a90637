#include "commands/rank_output.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <filesystem>

#include "commands/rank_records.h"
#include "graspq/common/error.h"
#include "graspq/experiments/csv.h"
#include "graspq/experiments/line_reader.h"
#include "io/grasp_json.h"

namespace graspq::app {
namespace {

using nlohmann::json;

std::vector<std::string> HeaderColumns(const json& header, const std::string& where) {
  GRASPQ_THROW_UNLESS(header.contains("measures") && header["measures"].is_array(), where,
                      ": header: expected \"measures\"");
  return header["measures"].get<std::vector<std::string>>();
}

/// Keys of the header that must agree between the run being resumed and this one.
const char* const kResumeKeys[] = {"measures", "sort_by", "shard", "options"};

}  // namespace

bool IsStreamHeaderLine(const json& line) {
  return line.is_object() && line.size() == 1 && line.contains("graspq_rank");
}

AtomicTextFile::AtomicTextFile(const std::string& path)
    : path_(path), tmp_(path + ".tmp." + std::to_string(::getpid())), out_(tmp_, std::ios::binary | std::ios::trunc) {
  GRASPQ_THROW_UNLESS(out_.good(), "cannot open '", path, "' for writing");
}

AtomicTextFile::~AtomicTextFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}

void AtomicTextFile::Write(const std::string& text) { out_ << text; }

void AtomicTextFile::Commit() {
  out_.flush();
  GRASPQ_THROW_UNLESS(out_.good(), "cannot write '", path_, "' (disk full?)");
  out_.close();
  GRASPQ_THROW_UNLESS(std::rename(tmp_.c_str(), path_.c_str()) == 0, "cannot move the output into place at '", path_,
                      "'");
  committed_ = true;
}

ScoredStreamWriter::ScoredStreamWriter(const std::string& jsonl_path, const std::string& csv_path,
                                       const json& header, const std::vector<std::string>& columns, bool append)
    : jsonl_path_(jsonl_path), csv_path_(csv_path), columns_(columns) {
  const auto mode = std::ios::binary | (append ? std::ios::app : std::ios::trunc);
  if (!jsonl_path.empty()) {
    jsonl_.open(jsonl_path, mode);
    GRASPQ_THROW_UNLESS(jsonl_.good(), "cannot open '", jsonl_path, "' for writing");
    if (!append) jsonl_ << json({{"graspq_rank", header}}).dump() << "\n";
  }
  if (!csv_path.empty()) {
    csv_.open(csv_path, mode);
    GRASPQ_THROW_UNLESS(csv_.good(), "cannot open '", csv_path, "' for writing");
    if (!append) csv_ << experiments::CsvLine(RecordCsvHeader(columns, false));
  }
}

void ScoredStreamWriter::Write(const json& record, const std::string& record_line) {
  if (jsonl_.is_open()) jsonl_ << record_line << "\n";
  if (csv_.is_open()) csv_ << experiments::CsvLine(RecordCsvFields(record, columns_, false));
  // Flush often enough that an interrupted run loses little, rarely enough not to cost a syscall a record.
  if (++since_flush_ >= 64) {
    since_flush_ = 0;
    if (jsonl_.is_open()) jsonl_.flush();
    if (csv_.is_open()) csv_.flush();
  }
}

void ScoredStreamWriter::Close() {
  if (jsonl_.is_open()) {
    jsonl_.flush();
    GRASPQ_THROW_UNLESS(jsonl_.good(), "cannot write '", jsonl_path_, "' (disk full?)");
    jsonl_.close();
  }
  if (csv_.is_open()) {
    csv_.flush();
    GRASPQ_THROW_UNLESS(csv_.good(), "cannot write '", csv_path_, "' (disk full?)");
    csv_.close();
  }
}

ResumeState PrepareResume(const std::string& jsonl_path, const std::string& csv_path, const json& header,
                          const std::vector<std::string>& columns) {
  ResumeState state;
  if (jsonl_path.empty() || !std::filesystem::exists(jsonl_path)) return state;
  experiments::LineReader in(jsonl_path);
  std::string line;
  GRASPQ_THROW_UNLESS(in.Next(&line), jsonl_path, ": empty scored stream; remove it or run without --resume");
  const std::string where1 = jsonl_path + ": line 1";
  const json first = ParseJsonText(line, where1);
  GRASPQ_THROW_UNLESS(IsStreamHeaderLine(first), where1, ": not a graspq rank scored stream (no header line)");
  for (const char* key : kResumeKeys) {
    const json& was = first["graspq_rank"].contains(key) ? first["graspq_rank"][key] : json(nullptr);
    GRASPQ_THROW_UNLESS(was == header[key], jsonl_path, ": cannot resume: it was scored with ", key, " = ", was.dump(),
                        ", this run has ", header[key].dump(), " (use the same options or another --stream)");
  }
  AtomicTextFile jsonl_out(jsonl_path);
  std::unique_ptr<AtomicTextFile> csv_out;
  if (!csv_path.empty()) csv_out = std::make_unique<AtomicTextFile>(csv_path);
  jsonl_out.Write(line + "\n");
  if (csv_out) csv_out->Write(experiments::CsvLine(RecordCsvHeader(columns, false)));
  while (in.Next(&line)) {
    json record;
    try {
      record = json::parse(line);
    } catch (const json::exception&) {
      record = json();
    }
    const bool complete = record.is_object() && record.contains("index") && record["index"].is_number_unsigned() &&
                          !in.last_line_unterminated();
    if (!complete) {
      // Only the last line can be cut short by an interrupted run; anything else is a damaged file.
      std::string rest;
      GRASPQ_THROW_UNLESS(!in.Next(&rest), jsonl_path, ": line ", in.line_number() - 1,
                          ": not a complete record, and more lines follow (damaged file; not resuming)");
      ++state.dropped;
      break;
    }
    const std::size_t index = record["index"].get<std::size_t>();
    if (index >= state.done.size()) state.done.resize(index + 1, false);
    state.done[index] = true;
    ++state.records;
    jsonl_out.Write(line + "\n");
    if (csv_out) csv_out->Write(experiments::CsvLine(RecordCsvFields(record, columns, false)));
  }
  jsonl_out.Commit();
  if (csv_out) csv_out->Commit();
  return state;
}

experiments::ExternalSortStats SortScoredStream(const std::string& in_path, const std::string& sort_by,
                                                const std::string& out_jsonl, const std::string& out_csv,
                                                const experiments::ExternalSortOptions& options) {
  experiments::LineReader in(in_path);
  std::string line;
  GRASPQ_THROW_UNLESS(in.Next(&line), in_path, ": empty file; expected a scored stream of graspq rank --stream");
  json header = ParseJsonText(line, in_path + ": line 1");
  GRASPQ_THROW_UNLESS(IsStreamHeaderLine(header), in_path,
                      ": line 1: not a scored stream of graspq rank --stream (no {\"graspq_rank\": ...} header)");
  header = header["graspq_rank"];
  const std::vector<std::string> columns = HeaderColumns(header, in_path);
  GRASPQ_THROW_UNLESS(std::find(columns.begin(), columns.end(), sort_by) != columns.end(), "--sort-by ", sort_by,
                      " is not among the measures of ", in_path, " (", json(columns).dump(), ")");
  std::unique_ptr<AtomicTextFile> jsonl, csv;
  if (!out_jsonl.empty()) jsonl = std::make_unique<AtomicTextFile>(out_jsonl);
  if (!out_csv.empty()) csv = std::make_unique<AtomicTextFile>(out_csv);
  header["sort_by"] = sort_by;
  header["order"] = "decreasing " + sort_by + "; ties by input index; candidates without it last";
  if (jsonl) jsonl->Write(json({{"graspq_rank", header}}).dump() + "\n");
  if (csv) csv->Write(experiments::CsvLine(RecordCsvHeader(columns, true)));
  std::size_t rank = 0;
  const auto stats = experiments::ExternalSortLines(
      [&](std::string* out) {
        while (in.Next(out)) {
          if (!out->empty()) return true;
        }
        return false;
      },
      [&](const std::string& text) {
        const std::string where = in_path + ": line " + std::to_string(in.line_number());
        const json record = ParseJsonText(text, where);
        GRASPQ_THROW_UNLESS(record.is_object() && record.contains("index") && record["index"].is_number_unsigned(),
                            where, ": not a scored record (no \"index\")");
        return std::make_pair(RecordScore(record, sort_by), record["index"].get<std::size_t>());
      },
      [&](const std::string& text) {
        json record = json::parse(text);
        record["rank"] = ++rank;
        if (jsonl) jsonl->Write(record.dump() + "\n");
        if (csv) csv->Write(experiments::CsvLine(RecordCsvFields(record, columns, true)));
      },
      options);
  if (jsonl) jsonl->Commit();
  if (csv) csv->Commit();
  return stats;
}

}  // namespace graspq::app
