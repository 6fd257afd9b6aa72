// Minimal CSV support for the docs/formats.md tables: split a line, format numbers compactly.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace gazeflow::csv {

// Splits on commas (the formats use no quoting).
std::vector<std::string> split(const std::string& line);
// Shortest decimal form that round-trips at `digits` significant digits ("" for NaN).
std::string num(double v, int digits = 10);
// Parses a finite number; nullopt for an empty or malformed field, NaN, inf or a literal out
// of double range (1e999).
std::optional<double> parse(const std::string& field);
// Parses a whole number in [0, INT_MAX] (frame numbers, counts): parse() and then a check, so
// that a huge or fractional value is an error instead of an undefined conversion to int.
std::optional<int> parse_count(const std::string& field);

}  // namespace gazeflow::csv
