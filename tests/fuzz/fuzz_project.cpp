// Fuzz target: a project file (core/io/project_file.h) parsed from the
// bytes, the way the studio opens one (missing meshes stand as placeholders,
// so a project whose mesh files are absent still loads as far as it can). A
// project is loaded or refused with a ProjectError; when it loads, it must
// save, the saved text must load again, and saving that must give the same
// bytes (the format's promise: save -> load -> save is byte-identical), or
// the target aborts. The project "lives" in a folder that does not exist, so
// relative mesh paths find no file.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "io/project_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hgrid::fuzz::setUpOnce();
  const std::filesystem::path file = "/nonexistent-hgrid-fuzz/fuzz.hgrid";
  const hgrid::ProjectLoadOptions options{hgrid::MissingMeshes::Placeholder};
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  hgrid::LoadedProject loaded;
  try {
    loaded = hgrid::parseProject(text, file, options);
  } catch (const hgrid::ProjectError&) {
    return 0;  // refused, naming the field: what a bad file gets
  }
  std::string saved, savedAgain;
  try {
    saved = hgrid::serializeProject(loaded.scene, file);
    savedAgain = hgrid::serializeProject(hgrid::parseProject(saved, file, options).scene, file);
  } catch (const hgrid::ProjectError& e) {
    hgrid::fuzz::fail(std::string("a loaded project does not save and load again: ") + e.what());
  }
  if (saved != savedAgain)
    hgrid::fuzz::fail("save -> load -> save differs:\n--- first save\n" + saved + "\n--- second save\n" + savedAgain);
  return 0;
}
