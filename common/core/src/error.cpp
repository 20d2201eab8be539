#include "gtamp/core/error.hpp"

#include <cstdio>

namespace gtamp {
namespace {
std::string compose(const std::string& file, const std::string& field, const std::string& message) {
  std::string text = file.empty() ? std::string("<input>") : file;
  if (!field.empty()) text += ": " + field;
  return text + ": " + message;
}
}  // namespace

std::string number_text(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

InputError::InputError(std::string file, std::string field, std::string message)
    : std::runtime_error(compose(file, field, message)), file_(std::move(file)), field_(std::move(field)) {}

}  // namespace gtamp
