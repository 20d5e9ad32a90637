#pragma once
/// \file
/// `graspq rank`'s outputs: the scored stream (JSON Lines + CSV, input order, written as results
/// complete, resumable), the ranked document (today's JSON + CSV of the best candidates) and the external
/// sort of a scored stream (`graspq rank --sort`). Format: docs/formats/candidates.md.

#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/experiments/external_sort.h"

namespace graspq::app {

/// The first line of a scored stream: {"graspq_rank": header}. `header` holds "measures", "sort_by",
/// "shard", "options" (everything that changes a record), "version", "source", "conventions".
bool IsStreamHeaderLine(const nlohmann::json& line);

/// A file written through a temporary beside it and renamed into place by Commit() (removed if never
/// committed), so that an interrupted writer leaves nothing half-written under the final name.
class AtomicTextFile {
 public:
  explicit AtomicTextFile(const std::string& path);
  ~AtomicTextFile();
  AtomicTextFile(const AtomicTextFile&) = delete;
  AtomicTextFile& operator=(const AtomicTextFile&) = delete;
  void Write(const std::string& text);
  /// Flushes and renames into place. Throws InputError naming the path on failure.
  void Commit();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes the scored stream: JSONL (header line, then one record per line) and CSV (header row, then one
/// row per record), each line flushed as it is written so that an interrupted run leaves a valid prefix
/// (at most a cut last line) for --resume. Either path may be empty.
class ScoredStreamWriter {
 public:
  /// `append`: continue files prepared by PrepareResume (no header written).
  ScoredStreamWriter(const std::string& jsonl_path, const std::string& csv_path, const nlohmann::json& header,
                     const std::vector<std::string>& columns, bool append);
  void Write(const nlohmann::json& record, const std::string& record_line);
  /// Throws InputError if a write failed (disk full).
  void Close();

 private:
  std::string jsonl_path_, csv_path_;
  std::ofstream jsonl_, csv_;
  std::vector<std::string> columns_;
  std::size_t since_flush_ = 0;
};

/// What a previous (interrupted) run left in the scored stream.
struct ResumeState {
  std::vector<bool> done;    ///< done[i]: candidate index i already has a record.
  std::size_t records = 0;   ///< Records kept.
  std::size_t dropped = 0;   ///< Lines dropped (a cut or unparsable last line).
  bool Done(std::size_t index) const { return index < done.size() && done[index]; }
};

/// Reads the scored stream `jsonl_path` of a previous run: checks that its header has the same measures,
/// sort_by, shard and options as `header` (InputError naming the difference otherwise), keeps every
/// complete record, drops an unparsable last line, and rewrites `jsonl_path` and `csv_path` (regenerated
/// from the records) to exactly those records, ready for appending. A missing file is a fresh start.
/// Memory: one bit per candidate index.
ResumeState PrepareResume(const std::string& jsonl_path, const std::string& csv_path, const nlohmann::json& header,
                          const std::vector<std::string>& columns);

/// Sorts a scored stream (`in_path`, JSON Lines written by rank) by `sort_by` (decreasing, ties by index,
/// no value last) in bounded memory, and writes the ranked JSON Lines (header line, then records with
/// "rank") to `out_jsonl` and the ranked CSV to `out_csv` (either may be empty), atomically. The measure
/// columns are the stream header's. Throws InputError naming the file and line for a malformed stream.
experiments::ExternalSortStats SortScoredStream(const std::string& in_path, const std::string& sort_by,
                                                const std::string& out_jsonl, const std::string& out_csv,
                                                const experiments::ExternalSortOptions& options);

}  // namespace graspq::app
