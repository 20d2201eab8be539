// A mesh file's bytes: the first byte picks the format (STL, OBJ, PLY, DAE), the rest is the
// file. Any input must end in a mesh (with its hull and padded hull) or an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "gtamp/core/error.hpp"
#include "gtamp/core/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // Files on which assimp loops are refused after 2 s here, not 20: time for other inputs.
  static const bool once = (gtamp::Mesh::set_reader_timeout(2.0), true);
  (void)once;
  static const char* const kNames[] = {"fuzz.stl", "fuzz.obj", "fuzz.ply", "fuzz.dae"};
  const std::string name = kNames[data[0] % 4];
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const auto mesh = gtamp::Mesh::parse(bytes, name);
    (void)mesh->inflated(0.01);
  } catch (const gtamp::InputError&) {
  }
  return 0;
}
