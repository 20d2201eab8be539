#pragma once
// Number and string formatting shared by the exporters.
#include <string>

namespace gtamp::execution::text {

/// printf-style "%.*f".
std::string fixed(double x, int digits);
/// The shortest text that reads back as x; "null" when x is not finite.
std::string json_number(double x);
/// A JSON string literal (quotes, backslashes and control characters escaped).
std::string json_string(const std::string& s);
/// A CSV field, quoted when it holds a comma, quote or line break.
std::string csv_field(const std::string& s);

}  // namespace gtamp::execution::text
