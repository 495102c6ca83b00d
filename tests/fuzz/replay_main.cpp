// The main of the fuzz targets in every build but the libFuzzer one
// (HGRID_FUZZ): runs LLVMFuzzerTestOneInput once on each file named on the
// command line, or on each regular file of a folder named (sorted, so a run
// is repeatable), and prints how many it ran. This is how CTest replays the
// committed seed corpus (tests/fuzz/corpus/TARGET/) in the Release and
// address builds, and how a crash found by a campaign is replayed under GCC.
// A target signals a failure by aborting, so an input that returns came
// through; the exit status is 2 when a path cannot be read or nothing ran
// (an empty corpus would otherwise pass by testing nothing).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

bool replayFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::cerr << file.string() << ": cannot read\n";
    return false;
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A copy of exactly `size` bytes, as libFuzzer passes: reading past it is a bug ASan sees.
  const std::vector<std::uint8_t> data(bytes.begin(), bytes.end());
  LLVMFuzzerTestOneInput(data.empty() ? nullptr : data.data(), data.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t ran = 0;
  bool ok = true;
  const auto replay = [&](const fs::path& file) {
    if (replayFile(file))
      ++ran;
    else
      ok = false;
  };
  for (int a = 1; a < argc; ++a) {
    const fs::path path = argv[a];
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      std::vector<fs::path> files;
      for (const fs::directory_entry& entry : fs::directory_iterator(path, ec))
        if (entry.is_regular_file()) files.push_back(entry.path());
      std::sort(files.begin(), files.end());
      for (const fs::path& file : files) replay(file);
    } else {
      replay(path);
    }
  }
  std::cout << "replayed " << ran << " input" << (ran == 1 ? "" : "s") << "\n";
  if (ran == 0) std::cerr << "no input replayed: name files or folders of inputs\n";
  return ok && ran > 0 ? 0 : 2;
}
