// A CBTAMP map YAML: parsed and checked; any input must end in a problem or an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "gtamp/core/error.hpp"
#include "gtamp/navigation/problem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    gtamp::nav::MapReport report;
    const auto problem = gtamp::nav::parse_map_yaml(text, "fuzz.yaml", 1, &report);
    gtamp::nav::check_problem(problem, "fuzz.yaml");
  } catch (const gtamp::InputError&) {
  }
  return 0;
}
