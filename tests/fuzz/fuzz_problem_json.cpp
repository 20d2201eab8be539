// Problem JSON as a daemon receives it: parsed, then resolved with no disk access (every
// file inlined). Any input must end in a Scene or an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "gtamp/core/error.hpp"
#include "gtamp/problem/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  gtamp::proto::Problem problem;
  try {
    gtamp::parse_json(text, problem, "fuzz");
    const gtamp::Scene scene = gtamp::Scene::from_received(problem, "fuzz");
    (void)scene.make_world(scene.settings().collision_margin);
  } catch (const gtamp::InputError&) {
  }
  return 0;
}
