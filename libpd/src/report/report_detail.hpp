#pragma once
/// @file report_detail.hpp
/// Private helpers shared by report*.cpp, plot.cpp and paper_check.cpp: number formatting, CSV
/// quoting and parsing. Not part of the public API.
#include <cstddef>
#include <string>
#include <vector>

#include "pd/atomic_output.hpp"

namespace pd::detail {

/// write_file_atomic moved to io/ (atomic_output.hpp), which writes with it too; also named
/// here so that report code written against its former name detail:: still builds.
using pd::write_file_atomic;

/// `%.10g` (DESIGN §6: full precision in the tables); NaN as an empty cell.
std::string format_g10(double v);

/// A CSV field, quoted (RFC 4180) when it holds a comma, quote, CR or LF.
std::string csv_field(const std::string& s);

/// One parsed CSV record with the 1-based line it starts on (for error messages).
struct CsvRecord {
  std::size_t line = 0;
  std::vector<std::string> fields;
};

/// Parses RFC 4180 CSV (quoted fields, "" escapes, CRLF or LF, a UTF-8 byte-order mark).
/// Blank lines and lines whose first character is '#' are skipped.
/// @param[in] text  the whole file
/// @param[in] path  file name for error messages
/// @throws geom::InputError for an unterminated quoted field
std::vector<CsvRecord> parse_csv(const std::string& text, const std::string& path);

/// Reads a whole file.
/// @throws geom::InputError naming the file when it cannot be opened
std::string read_file(const std::string& path, const std::string& what);

/// Parses a number (surrounding blanks allowed, the whole field must be used).
/// @return false for an empty or malformed field
bool parse_double(const std::string& s, double& out);

/// Trims blanks (space, tab, CR, LF) at both ends.
std::string trim(const std::string& s);

}  // namespace pd::detail
