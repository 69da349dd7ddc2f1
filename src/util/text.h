#pragma once
// Small text helpers for the dataset readers: whitespace splitting, strict number parsing.

#include <string>
#include <string_view>
#include <vector>

namespace rpr {

// Splits on spaces, tabs and (trailing) carriage returns; empty fields are dropped.
std::vector<std::string_view> split_whitespace(std::string_view line);

// Splits on one delimiter character, keeping empty fields; a trailing '\r' is removed first.
std::vector<std::string_view> split_char(std::string_view line, char delimiter);

// Parses the whole field as a double, or returns false (no partial parse, no "1.0abc").
// NaN and Inf parse (the caller decides whether they are allowed).
bool parse_double(std::string_view field, double* value);

// Strict double parse that throws InputError "<where>: <what> '<field>' is not a number".
double parse_double_or_throw(std::string_view field, const std::string& where,
                             const std::string& what);

// True when `text` ends with `suffix` (every text ends with "").
bool ends_with(std::string_view text, std::string_view suffix);
bool starts_with(std::string_view text, std::string_view prefix);

// Removes leading and trailing whitespace (including '\r').
std::string_view trim(std::string_view text);

// A CSV field (RFC 4180) holding `text`: as is, or double-quoted with '"' doubled when it
// holds a comma, a quote, a newline or a carriage return. Every CSV writer of names uses it.
std::string csv_field(std::string_view text);

// Reads a whole text file into lines; throws InputError naming the file when unreadable.
std::vector<std::string> read_lines(const std::string& path);

}  // namespace rpr
