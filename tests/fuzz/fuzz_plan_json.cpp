// Plan JSON checked by the validator against examples/tiny.json: any input must end in a
// report (valid or not) or an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "gtamp/core/error.hpp"
#include "gtamp/problem/scene.hpp"
#include "gtamp/validator/validator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const gtamp::Scene scene = gtamp::Scene::load(GTAMP_SOURCE_DIR "/examples/tiny.json");
  const std::string text(reinterpret_cast<const char*>(data), size);
  gtamp::proto::Plan plan;
  try {
    gtamp::parse_json(text, plan, "fuzz");
    (void)gtamp::validate_plan(scene, plan);
  } catch (const gtamp::InputError&) {
  }
  return 0;
}
