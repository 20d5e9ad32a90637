// `graspq rank CANDIDATES`: scores many candidate grasps — contact sets (as for `graspq score`) or hand
// configurations (hand + wrist pose + joints / pre-shape activation + object, closed and scored as the
// planner does) — streaming: a bounded window of candidates in flight across the worker threads
// (experiments/ordered_stream.h), records emitted in input order as they complete. Outputs: the scored
// stream (--stream PREFIX: PREFIX.jsonl + PREFIX.csv, resumable) and/or the ranked document of the best
// --top K (a bounded heap; all candidates when neither --top nor --stream is given), and `--sort` of a
// scored stream in bounded memory. Format: docs/formats/candidates.md. This file parses options and
// wires the pieces: candidates (apps/io/candidates_json.h), per-candidate records (rank_records.h),
// outputs (rank_output.h).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands/command.h"
#include "commands/object_options.h"
#include "commands/rank.h"
#include "commands/rank_output.h"
#include "commands/rank_records.h"
#include "graspq/common/error.h"
#include "graspq/common/version.h"
#include "graspq/experiments/csv.h"
#include "graspq/experiments/ordered_stream.h"
#include "graspq/experiments/progress.h"
#include "graspq/experiments/shard.h"
#include "graspq/experiments/top_k.h"
#include "graspq/planner/parallel.h"
#include "io/candidates_json.h"
#include "io/output.h"
#include "io/reproducer.h"
#include "io/result_scene.h"
#include "io/cli_checks.h"

namespace graspq::app {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// Failures listed in the summary (all are in the records).
constexpr std::size_t kSummaryFailures = 100;


std::set<std::string> ParseMeasures(const RankArgs& a) {
  std::set<std::string> measures;
  std::stringstream s(a.measures);
  std::string m;
  const auto& all = RankMeasureNames();
  while (std::getline(s, m, ',')) {
    GRASPQ_THROW_UNLESS(std::find(all.begin(), all.end(), m) != all.end(), "--measures: '", m,
                        "' is not one of Q_S, Q_F, Q_U, PCR, PGR");
    measures.insert(m);
  }
  if (a.scoring.robustness.no_pgr) measures.erase("PGR");
  GRASPQ_THROW_UNLESS(!measures.empty(), "--measures: no measure given");
  const std::string worst = WorstCaseBase(a.sort_by);
  const std::string sort_measure = worst.empty() ? a.sort_by : worst;
  GRASPQ_THROW_UNLESS(worst.empty() || worst.rfind("Q_", 0) == 0, "--sort-by ", a.sort_by,
                      ": the worst case exists for Q_S, Q_F and Q_U only");
  GRASPQ_THROW_UNLESS(measures.count(sort_measure), "--sort-by ", a.sort_by, " must be one of the --measures (",
                      a.measures, ")");
  return measures;
}

json Conventions() {
  return {{"units", {{"length", "m"}, {"force", "N"}, {"Q", "N (moments divided by the torque radius)"}}},
          {"contact_sets", "as graspq score: the file's conventions (docs/formats/grasp.md) and the --cone, "
                           "--edges, --force-bound overrides"},
          {"hand_configurations",
           "as graspq plan: closing model, realizable force bounds, reference point = object centre of mass, "
           "torque radius = object torque radius (docs/planner.md)"}};
}

/// Everything that changes a record (checked by --resume).
json OptionsJson(const RankArgs& a) {
  const RankScoring& s = a.scoring;
  return {{"cone", s.cone},
          {"edges", s.edges},
          {"force_bound", s.force_bound},
          {"tolerance", s.tolerance},
          {"max_queries", s.max_queries},
          {"pcr_method", s.robustness.pcr_method},
          {"pgr_max_evaluations", s.robustness.pgr_max_evaluations},
          {"pgr_time_limit_s", s.robustness.pgr_time_limit_s},
          {"friction", a.friction},
          {"on_error", a.on_error}};
}

/// stdin copied to a temporary file (the input is read twice: validation, then scoring), removed at exit.
class StdinCopy {
 public:
  StdinCopy() {
    path_ = (std::filesystem::temp_directory_path() / ("graspq_rank_stdin_" + std::to_string(::getpid()))).string();
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    GRASPQ_THROW_UNLESS(out.good(), "cannot buffer stdin in '", path_, "'");
    out << std::cin.rdbuf();
  }
  ~StdinCopy() { std::remove(path_.c_str()); }
  StdinCopy(const StdinCopy&) = delete;
  StdinCopy& operator=(const StdinCopy&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// One scored candidate on its way from a worker to the writers.
struct Scored {
  std::size_t index = 0;
  std::string kind, status;
  json record;
  std::string line;  // record.dump()
  double score = 0.0;
};

/// Counts and failures of a run.
struct RunSummary {
  std::size_t candidates = 0, in_shard = 0, resumed = 0, scored = 0, contact_sets = 0, hand_configurations = 0;
  std::map<std::string, std::size_t> by_status;
  json failures = json::array();
  std::size_t failures_total = 0;

  json ToJson(double seconds) const {
    json j = {{"candidates", candidates},     {"in_shard", in_shard},           {"already_scored", resumed},
              {"scored", scored},             {"by_status", by_status},         {"failures", failures_total},
              {"failures_listed", failures},  {"seconds", seconds},
              {"result", CompletionName(failures_total > 0)}};
    return j;
  }
};

/// The candidates as documents and messages name them.
std::string SourceName(const RankArgs& a) { return a.source_name.empty() ? a.candidates : a.source_name; }

std::string DefaultFailuresDir(const RankArgs& a) {
  if (!a.failures_dir.empty()) return a.failures_dir;
  if (!a.stream_prefix.empty()) return a.stream_prefix + ".failures";
  if (!a.out_prefix.empty()) return a.out_prefix + ".failures";
  if (!a.out_json.empty()) return a.out_json + ".failures";
  return "graspq_rank_failures";
}

/// The ranked document (`graspq rank`'s JSON before streaming): the kept records, best first, with "rank".
json RankedDocument(const RankArgs& a, const std::vector<std::string>& columns, const RunSummary& sum, int threads,
                    std::vector<Scored>* best, double seconds) {
  json list = json::array();
  for (std::size_t r = 0; r < best->size(); ++r) {
    json item = json::parse((*best)[r].line);
    (*best)[r].line.clear();
    item["rank"] = r + 1;
    list.push_back(std::move(item));
  }
  json doc = {{"graspq", {{"version", kVersion}, {"command", "rank"}}},
              {"source", SourceName(a)},
              {"sort_by", a.sort_by},
              {"order", "decreasing " + a.sort_by + "; ties by input index; candidates without it last"},
              {"measures", columns},
              {"counts",
               {{"candidates", sum.scored + sum.resumed},
                {"contact_sets", sum.contact_sets},
                {"hand_configurations", sum.hand_configurations}}},
              {"threads", threads},
              {"conventions", Conventions()},
              {"seconds", seconds},
              {"summary", sum.ToJson(seconds)},
              {"candidates", list}};
  if (a.top_k > 0) doc["top"] = a.top_k;
  return doc;
}

std::string RankedTable(const RankArgs& a, const std::vector<std::string>& columns, const json& doc) {
  std::ostringstream t;
  const json& list = doc["candidates"];
  t << "graspq rank  " << SourceName(a) << ": " << doc["summary"]["scored"].get<std::size_t>() << " candidates, sorted by "
    << a.sort_by << "\n\n";
  t << std::left << std::setw(6) << "rank" << std::setw(8) << "index" << std::setw(16) << "id" << std::setw(10)
    << "kind" << std::setw(20) << "status";
  for (const auto& m : columns) t << std::setw(12) << m;
  t << "\n";
  for (std::size_t r = 0; r < list.size() && static_cast<int>(r) < a.rows; ++r) {
    const json& item = list[r];
    const std::string id = item["id"].is_string() ? item["id"].get<std::string>() : item["id"].dump();
    t << std::left << std::setw(6) << r + 1 << std::setw(8) << item["index"].dump() << std::setw(16) << id.substr(0, 15)
      << std::setw(10) << item["kind"].get<std::string>() << std::setw(20) << item["status"].get<std::string>();
    for (const auto& m : columns) {
      const double v = RecordScore(item, m);
      std::ostringstream cell;
      if (std::isnan(v)) {
        cell << "-";
      } else {
        cell << std::setprecision(5) << v;
      }
      t << std::setw(12) << cell.str();
    }
    t << "\n";
  }
  if (static_cast<int>(list.size()) > a.rows) t << "... (" << list.size() - a.rows << " more; --rows N)\n";
  return t.str();
}

std::string SummaryText(const json& s) {
  std::ostringstream t;
  t << "graspq rank: " << s["result"].get<std::string>() << ": " << s["scored"] << " scored";
  if (s["already_scored"].get<std::size_t>() > 0) t << " (+" << s["already_scored"] << " already scored)";
  t << " in " << std::fixed << std::setprecision(1) << s["seconds"].get<double>() << " s;";
  for (const auto& [status, n] : s["by_status"].items()) t << " " << status << " " << n;
  t << "\n";
  for (const auto& f : s["failures_listed"]) {
    t << "  candidate " << f["index"] << " (" << f["where"].get<std::string>() << "): " << f["status"].get<std::string>()
      << ": " << f["error"].get<std::string>();
    if (f.contains("reproduce")) t << "\n    reproduce: " << f["reproduce"].get<std::string>();
    t << "\n";
  }
  return t.str();
}

int RunSort(const RankArgs& a, const CommandContext& ctx) {
  GRASPQ_THROW_UNLESS(!a.out_prefix.empty() || !a.out_json.empty() || !a.out_csv.empty(),
                      "--sort: give --out PREFIX (writes PREFIX.jsonl and PREFIX.csv), --out-json or --out-csv");
  const std::string jsonl = !a.out_json.empty() ? a.out_json : (a.out_prefix.empty() ? "" : a.out_prefix + ".jsonl");
  const std::string csv = !a.out_csv.empty() ? a.out_csv : (a.out_prefix.empty() ? "" : a.out_prefix + ".csv");
  for (const std::string& out : {jsonl, csv}) {
    std::error_code ec;
    GRASPQ_THROW_UNLESS(out.empty() || !std::filesystem::equivalent(out, a.candidates, ec), "output file '", out,
                        "' is the input itself; choose another --out");
  }
  experiments::ExternalSortOptions so;
  so.max_lines_in_memory = a.sort_chunk;
  const auto t0 = Clock::now();
  const auto stats = SortScoredStream(a.candidates, a.sort_by, jsonl, csv, so);
  const json out = {{"graspq", {{"version", kVersion}, {"command", "rank --sort"}}},
                    {"source", SourceName(a)},
                    {"sort_by", a.sort_by},
                    {"records", stats.lines},
                    {"temporary_runs", stats.runs},
                    {"merge_passes", stats.merge_passes},
                    {"outputs", {{"jsonl", jsonl}, {"csv", csv}}},
                    {"seconds", std::chrono::duration<double>(Clock::now() - t0).count()}};
  *ctx.out << out.dump(2) << "\n";
  return 0;
}

}  // namespace

int RunRank(const RankArgs& a, const CommandContext& ctx) {
  RankArgs args = a;
  args.scoring.measures = ParseMeasures(a);
  if (a.sort) return RunSort(a, ctx);
  GRASPQ_THROW_UNLESS(!a.resume || !a.stream_prefix.empty(), "--resume needs --stream PREFIX (the scored stream to "
                      "continue)");
  GRASPQ_THROW_UNLESS(a.scene.empty() || a.top_k > 0 || a.stream_prefix.empty(),
                      "--scene needs the ranked document: give --top K, or drop --stream");
  if (!a.scene.empty()) CheckSceneFileName(a.scene, "--scene");
  const experiments::ShardSpec shard = experiments::ParseShard(a.shard);
  const bool skip_invalid = a.on_error == "skip";
  std::vector<std::string> columns;  // measure order as in RankMeasureNames
  for (const auto& m : RankMeasureNames()) {
    if (args.scoring.measures.count(m)) columns.push_back(m);
  }
  const std::string jsonl_path = a.stream_prefix.empty() ? "" : a.stream_prefix + ".jsonl";
  const std::string stream_csv = a.stream_prefix.empty() ? "" : a.stream_prefix + ".csv";
  const std::string json_path = !a.out_json.empty() ? a.out_json : (a.out_prefix.empty() ? "" : a.out_prefix + ".json");
  const std::string csv_path = !a.out_csv.empty() ? a.out_csv : (a.out_prefix.empty() ? "" : a.out_prefix + ".csv");
  std::optional<StdinCopy> stdin_copy;
  if (a.candidates == "-") stdin_copy.emplace();
  const std::string input = stdin_copy ? stdin_copy->path() : a.candidates;
  const std::string display = !a.source_name.empty() ? a.source_name : stdin_copy ? "<stdin>" : a.candidates;
  for (const std::string& out : {json_path, csv_path, jsonl_path, stream_csv}) {
    std::error_code ec;
    GRASPQ_THROW_UNLESS(out.empty() || !std::filesystem::equivalent(out, input, ec), "output file '", out,
                        "' is the candidates file itself; choose another --out");
  }
  const CandidatesFormat format = a.input_format == "jsonl"  ? CandidatesFormat::kJsonLines
                                  : a.input_format == "json" ? CandidatesFormat::kDocument
                                                             : GuessCandidatesFormat(a.candidates);
  const std::filesystem::path base = !a.base_dir.empty() ? std::filesystem::absolute(a.base_dir)
                                     : stdin_copy       ? std::filesystem::current_path()
                                                        : std::filesystem::absolute(a.candidates).parent_path();
  CandidateSettings cs;
  cs.friction = a.friction;
  cs.robustness = a.scoring.robustness;
  cs.repair = a.object_load.repair;
  cs.object_size = a.object_load.size;
  CandidateParser parser(base, cs);
  const auto t0 = Clock::now();

  // Pass 1: validate every candidate before any work (with --on-error stop the first bad one is exit 2)
  // and count them for the progress bar. One candidate in memory at a time (JSON Lines).
  RunSummary sum;
  {
    CandidateSource check(input, display, format, a.defaults_file, &parser);
    while (std::optional<Candidate> c = check.Next(skip_invalid)) {
      ++sum.candidates;
      if (shard.Contains(c->index)) ++sum.in_shard;
    }
  }
  const json header = {{"version", kVersion},   {"source", SourceName(a)},  {"measures", columns},
                       {"sort_by", a.sort_by},  {"shard", shard.ToString()}, {"options", OptionsJson(a)},
                       {"conventions", Conventions()}};
  ResumeState resume;
  if (a.resume) resume = PrepareResume(jsonl_path, stream_csv, header, columns);
  std::optional<ScoredStreamWriter> stream;
  if (!jsonl_path.empty()) stream.emplace(jsonl_path, stream_csv, header, columns, a.resume && resume.records > 0);

  // The ranked document: the --top K best, or every record when there is no scored stream to sort later.
  const bool ranked = a.top_k > 0 || a.stream_prefix.empty();
  experiments::TopK<Scored> best(a.top_k > 0 ? a.top_k : std::numeric_limits<std::size_t>::max());
  const int threads = planner::ResolveThreads(a.threads);
  const std::string failures_dir = DefaultFailuresDir(a);
  const bool bar = ctx.err_is_tty && !a.quiet;
  const std::size_t todo = sum.in_shard;
  auto last_bar = Clock::now();

  // Pass 2: score. The source is read on this thread; candidates of other shards and those already in
  // the stream are skipped before they enter the window.
  CandidateSource source(input, display, format, a.defaults_file, &parser);
  std::function<std::optional<Candidate>()> next = [&]() -> std::optional<Candidate> {
    while (std::optional<Candidate> c = source.Next(skip_invalid)) {
      if (!shard.Contains(c->index)) continue;
      if (resume.Done(c->index)) {
        ++sum.resumed;
        continue;
      }
      return c;
    }
    return std::nullopt;
  };
  std::function<Scored(Candidate&)> work = [&](Candidate& c) {
    Scored s;
    s.index = c.index;
    s.kind = c.kind;
    if (c.kind == "invalid") {
      s.record = InvalidRecord(c);
    } else {
      try {
        s.record = ScoreCandidate(c, args.scoring);
      } catch (const InputError& e) {
        if (!skip_invalid) throw;  // --on-error stop: bad values found while scoring stop the run (exit 2)
        c.error = e.what();
        s.record = InvalidRecord(c);
      } catch (const std::exception& e) {  // a numerical failure or internal error stays local
        s.record = FailureRecord(c, e.what(), WriteReproducer(c, args.scoring, failures_dir), args.scoring);
      }
    }
    s.status = s.record["status"].get<std::string>();
    s.line = s.record.dump();
    s.score = RecordScore(s.record, a.sort_by);
    return s;
  };
  std::function<void(Scored&&)> emit = [&](Scored&& s) {
    ++sum.scored;
    ++sum.by_status[s.status];
    sum.contact_sets += s.kind == "contacts";
    sum.hand_configurations += s.kind == "hand";
    if (s.status == "numerical_failure" || s.status == "invalid_input") {
      ++sum.failures_total;
      if (sum.failures.size() < kSummaryFailures) {
        json f = {{"index", s.index},
                  {"id", s.record["id"]},
                  {"status", s.status},
                  {"where", s.record.contains("line") ? display + ": line " + s.record["line"].dump()
                                                      : display + ": candidates[" + std::to_string(s.index) + "]"},
                  {"error", s.record["error"]}};
        for (const char* k : {"reproducer", "reproduce"}) {
          if (s.record.contains(k)) f[k] = s.record[k];
        }
        sum.failures.push_back(f);
      }
    }
    if (stream) stream->Write(s.record, s.line);
    if (ranked) {
      const double score = s.score;
      const std::size_t index = s.index;
      s.record = json();  // keep the compact text only; parsed again for the ranked document
      best.Push(score, index, std::move(s));
    }
    const auto now = Clock::now();
    if (bar && (now - last_bar > std::chrono::milliseconds(200) || sum.scored + sum.resumed == todo)) {
      last_bar = now;
      *ctx.err << "\r" << experiments::FormatProgress(sum.scored + sum.resumed, todo,
                                                      std::chrono::duration<double>(now - t0).count())
               << std::flush;
    }
  };
  experiments::OrderedStreamOptions so;
  so.threads = threads;
  so.window = a.window;
  experiments::StreamInOrder<Candidate, Scored>(next, work, emit, so);
  if (bar) *ctx.err << "\n";
  if (stream) stream->Close();

  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const json summary = sum.ToJson(seconds);
  std::string text;
  json doc;
  if (ranked) {
    std::vector<Scored> list = best.TakeSorted();
    doc = RankedDocument(a, columns, sum, threads, &list, seconds);
    if (!jsonl_path.empty()) doc["stream"] = {{"jsonl", jsonl_path}, {"csv", stream_csv}};
    text = doc.dump(2) + "\n";
    if (!json_path.empty()) WriteFileAtomically(json_path, text);
    if (!csv_path.empty()) {
      std::string csv = experiments::CsvLine(RecordCsvHeader(columns, true));
      for (const auto& item : doc["candidates"]) csv += experiments::CsvLine(RecordCsvFields(item, columns, true));
      WriteFileAtomically(csv_path, csv);
    }
  } else {
    doc = {{"graspq", {{"version", kVersion}, {"command", "rank"}}},
           {"source", SourceName(a)},
           {"stream", {{"jsonl", jsonl_path}, {"csv", stream_csv}}},
           {"shard", shard.ToString()},
           {"threads", threads},
           {"summary", summary}};
    text = doc.dump(2) + "\n";
  }
  // Final results are complete here (`doc`, and the stream files): the place for further consumers.
  if (!a.scene.empty()) {
    ViewOptions view;
    view.grasp = "all";
    WriteResultSceneFile(a.scene, doc, a.candidates, view);
  }
  if (a.format == OutputFormat::kJson) {
    *ctx.out << text;
  } else {
    *ctx.out << (ranked ? RankedTable(a, columns, doc) : std::string()) << SummaryText(summary);
  }
  if (!a.quiet && (sum.failures_total > 0 || !ranked) && a.format == OutputFormat::kJson) *ctx.err << SummaryText(summary);
  return sum.failures_total > 0 ? kExitCompletedWithFailures : 0;
}

void RegisterRankCommand(CLI::App& app, CommandAction* selected) {
  auto* cmd = app.add_subcommand(
      "rank",
      "Score and rank many candidate grasps (contact sets or hand configurations) with every measure, streaming "
      "across threads; ranked list and scored stream as JSON / JSON Lines and CSV (docs/formats/candidates.md). "
      "Exit code 3: completed, but some candidates failed (listed in the summary, with reproducers)");
  auto a = std::make_shared<RankArgs>();
  cmd->add_option("candidates", a->candidates,
                  "Candidates: a JSON document or JSON Lines (*.jsonl) (docs/formats/candidates.md), - for stdin; "
                  "with --sort, a scored stream (*.jsonl of --stream)")
      ->required();
  cmd->add_option("--input-format", a->input_format, "auto (by extension: .jsonl/.ndjson = JSON Lines), json, jsonl")
      ->check(CLI::IsMember({"auto", "json", "jsonl"}));
  cmd->add_option("--defaults", a->defaults_file, "JSON file with the hand-configuration defaults (JSON Lines input)");
  cmd->add_option("--measures", a->measures, "Comma list of Q_S, Q_F, Q_U, PCR, PGR (default all)");
  cmd->add_option("--sort-by", a->sort_by, "Measure to rank by, decreasing (default Q_F); Q_S_worst, Q_F_worst, "
                                           "Q_U_worst: the certified worst case under the candidates' contact uncertainty");
  cmd->add_option("--out", a->out_prefix, "Ranked outputs: write PREFIX.json and PREFIX.csv (atomically); with "
                                          "--sort, PREFIX.jsonl and PREFIX.csv");
  cmd->add_option("--out-json", a->out_json, "Write the ranked list as JSON to this file (--sort: JSON Lines)");
  cmd->add_option("--out-csv", a->out_csv, "Write the ranked list as CSV to this file");
  cmd->add_option("--scene", a->scene,
                  "Also write the ranked hand-configuration candidates as a glTF scene (FILE.glb) or viewer page "
                  "(FILE.html); needs the ranked document (--top K, or no --stream)");
  cmd->add_option("--stream", a->stream_prefix,
                  "Scored stream: PREFIX.jsonl and PREFIX.csv, every candidate in input order, written as results "
                  "complete (memory independent of the number of candidates); without --top no ranked list is kept");
  cmd->add_option("--top", a->top_k, "Keep only the K best (bounded heap) in the ranked list")
      ->check(app::Positive());
  cmd->add_option("--rows", a->rows, "Rows shown by --format table (default 20)")->check(app::Positive());
  cmd->add_flag("--sort", a->sort, "Sort a scored stream (the positional file) by --sort-by in bounded memory "
                                   "(temporary files); writes --out PREFIX.jsonl / .csv");
  cmd->add_option("--sort-chunk", a->sort_chunk, "--sort: records held in memory per sorted run (default 50000)")
      ->check(app::Positive());
  cmd->add_option("--shard", a->shard, "Score only shard I of N (candidate index mod N = I, 0 <= I < N)");
  cmd->add_flag("--resume", a->resume, "Continue --stream PREFIX: skip candidates already scored in it");
  cmd->add_option("--on-error", a->on_error,
                  "Invalid candidates: stop (default: exit 2 before any work) or skip (record invalid_input and go on); "
                  "numerical failures are always recorded and skipped")
      ->check(CLI::IsMember({"stop", "skip"}));
  cmd->add_option("--failures-dir", a->failures_dir,
                  "Where reproducer files of failed candidates go (default PREFIX.failures beside the output)");
  cmd->add_option("--window", a->window, "Candidates in flight at most (default 4 x threads, at least 8)")
      ->check(app::Positive());
  cmd->add_option("--test-fail-contacts", a->scoring.test_fail_contacts,
                  "Fault injection for tests: contact sets with N contacts fail")
      ->group("");  // hidden
  cmd->add_option("--threads", a->threads, "Worker threads (0 = all cores; the output does not depend on it)")
      ->check(app::NonNegative());
  cmd->add_flag("--quiet", a->quiet, "No progress bar, no summary on stderr");
  cmd->add_option("--cone", a->scoring.cone, "Contact sets: override the friction-cone model (linear or exact)")
      ->check(CLI::IsMember({"linear", "exact"}));
  cmd->add_option("--edges", a->scoring.edges, "Contact sets: override the linear-cone edges (3..4096)")
      ->check(app::InRange(3, 4096));
  cmd->add_option("--force-bound", a->scoring.force_bound, "Contact sets: override the force bound (normal or magnitude)")
      ->check(CLI::IsMember({"normal", "magnitude"}));
  cmd->add_option("--tolerance", a->scoring.tolerance, "Relative tolerance of Q (default 1e-9 linear, 1e-6 exact cones)")
      ->check(app::InRange(0, 1, true));
  cmd->add_option("--max-queries", a->scoring.max_queries, "Support-query budget per measure (default 20000)")
      ->check(app::Positive());
  cmd->add_option("--friction", a->friction, "Hand configurations: friction coefficient unless the file gives one")
      ->check(app::NonNegative());
  // --pcr-method, --pgr-max-evaluations, --pgr-time-limit, --pgr-threads, --no-pgr (as `graspq score`); for hand
  // configurations the PGR budget defaults to the planner's (400 evaluations).
  AddRobustnessOptions(*cmd, &a->scoring.robustness);
  AddObjectLoadOptions(*cmd, &a->object_load);
  AddFormatOption(*cmd, &a->format);
  cmd->callback([selected, a]() { *selected = [a](const CommandContext& ctx) { return RunRank(*a, ctx); }; });
}

}  // namespace graspq::app
