#include <map>

#include "commands/command.h"

namespace graspq::app {

void AddFormatOption(CLI::App& cmd, OutputFormat* format) {
  const std::map<std::string, OutputFormat> names{{"json", OutputFormat::kJson},
                                                  {"table", OutputFormat::kTable}};
  cmd.add_option("--format", *format, "Output format: json (default) or table")
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case));
}

}  // namespace graspq::app
