#pragma once
/// \file
/// Minimal RFC 4180 CSV writing and reading for the experiment outputs (runs.csv, figure tables,
/// ranked candidate lists). Numbers are written with 17 significant digits so that they round-trip.

#include <string>
#include <vector>

namespace graspq::experiments {

/// A field, quoted ("…", inner quotes doubled) if it contains a comma, a quote, CR or LF.
std::string CsvField(const std::string& text);

/// A number with 17 significant digits ("%.17g"); "nan", "inf", "-inf" for non-finite values.
std::string CsvNumber(double value);

/// One CSV line (fields joined by commas, each through CsvField) followed by "\n".
std::string CsvLine(const std::vector<std::string>& fields);

/// Parses CSV text into rows of fields (quoted fields, doubled quotes, CRLF or LF line ends; a final
/// line without a newline counts; empty lines are skipped). Throws InputError naming `what` and the
/// line if a quoted field is not closed.
std::vector<std::vector<std::string>> ParseCsv(const std::string& text, const std::string& what = "CSV");

}  // namespace graspq::experiments
