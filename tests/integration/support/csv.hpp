#pragma once
// The CSV files the programs write (vdr-experiment's runs.csv, kills.csv),
// read back by header name.

#include <map>
#include <string>
#include <vector>

namespace vdr::test {

// Fields of one CSV line; "..." fields may hold commas and "" for a quote.
std::vector<std::string> csv_fields(const std::string& line);

using CsvRow = std::map<std::string, std::string>;
// The rows of a file with a header line, each by column name. Throws
// std::runtime_error naming the file and the line when a row has another
// number of fields than the header; a missing file has no rows.
std::vector<CsvRow> read_csv(const std::string& path);

}  // namespace vdr::test
