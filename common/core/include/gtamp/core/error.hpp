#pragma once
/// Errors that cross module boundaries. Expected planning failures are typed results,
/// not exceptions; these are for bad input and broken contracts.
#include <stdexcept>
#include <string>

namespace gtamp {

/// Bad user input: a file that does not parse, a name that does not exist, a value out of
/// range. `what()` names the file, the field and the bad value.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string message);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  std::string field_;
};

/// A number as messages show it: the shortest of fixed and exponent form ("%g": 20, 0.5, 4.4e+102).
std::string number_text(double v);

}  // namespace gtamp
