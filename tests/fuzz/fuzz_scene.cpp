// Scene YAML (common/scene): load_scene, which reads a file and checks that the
// models it names exist in deploy/models.

#include "fuzz_support.hpp"

#include <vdr/scene/scene.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vdr::fuzz::write_input_file(data, size, ".yaml");
  try {
    (void)vdr::scene::load_scene(path, VDR_SOURCE_DIR "/deploy/models");
  } catch (const vdr::scene::SceneError&) {
  }
  return 0;
}
