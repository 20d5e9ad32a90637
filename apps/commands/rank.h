#pragma once
/// \file
/// `graspq rank` as a function: the run's options and the run itself, writing to the context's streams
/// and the files the options name. Used by the CLI (RegisterRankCommand) and the Python package
/// (python/src/rank.cc, `graspq.rank`), so both produce the same documents.

#include <cstddef>
#include <string>

#include "commands/command.h"
#include "commands/object_options.h"
#include "commands/rank_records.h"

namespace graspq::app {

/// The options of one `graspq rank` run (its flags; defaults are the CLI's).
struct RankArgs {
  std::string candidates;
  ObjectLoadArgs object_load;  // --repair, --object-size (hand configurations' mesh-file objects)
  std::string input_format = "auto";  // auto | json | jsonl
  std::string defaults_file;
  std::string measures = "Q_S,Q_F,Q_U,PCR,PGR";
  std::string sort_by = "Q_F";
  std::string out_prefix, out_json, out_csv;
  std::string stream_prefix;
  std::string scene;  // --scene FILE.glb|FILE.html: the ranked hand-configuration candidates
  std::string failures_dir;
  std::string shard = "0/1";
  std::string on_error = "stop";
  bool resume = false;
  bool sort = false;
  std::size_t sort_chunk = 50000;
  std::size_t window = 0;
  std::size_t top_k = 0;  // 0: not given
  int rows = 20;           // rows shown by --format table
  int threads = 0;
  bool quiet = false;
  OutputFormat format = OutputFormat::kJson;
  RankScoring scoring;
  double friction = 0.5;
  /// Folder that relative paths inside the candidates resolve against; "" = the candidates file's folder
  /// (the working directory for stdin).
  std::string base_dir;
  /// Names the candidates in documents and messages; "" = `candidates` as given.
  std::string source_name;
};

/// Runs `graspq rank` with `args`: the ranked document (JSON or table) on ctx.out, progress and the summary
/// on ctx.err, files as the options say. Returns the exit code: 0, or 3 when the run completed with failed
/// candidates (recorded, with reproducers). Throws InputError for invalid options or candidates (--on-error
/// stop).
int RunRank(const RankArgs& args, const CommandContext& ctx);

}  // namespace graspq::app
