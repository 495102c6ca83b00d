#include "io/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <string>

#include <signal.h>
#include <unistd.h>

namespace hgrid {

namespace fs = std::filesystem;

namespace {

std::string temporaryPrefix(const fs::path& file) { return file.filename().string() + ".tmp-"; }

// The process that wrote a temporary named PREFIX + "PID-N", or 0 when the
// name is not one of ours.
pid_t writerOf(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return 0;
  const char* first = name.data() + prefix.size();
  const char* last = name.data() + name.size();
  long long pid = 0;
  const auto [end, ec] = std::from_chars(first, last, pid);
  if (ec != std::errc() || end == last || *end != '-' || pid <= 0) return 0;
  return pid_t(pid);
}

bool processGone(pid_t pid) { return ::kill(pid, 0) == -1 && errno == ESRCH; }

// Temporaries of this file whose writer no longer runs: what a killed save
// leaves. Best effort: a folder that cannot be listed keeps them.
void removeStaleTemporaries(const fs::path& file) {
  const std::string prefix = temporaryPrefix(file);
  std::error_code ec;
  const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t writer = writerOf(it->path().filename().string(), prefix);
    if (writer != 0 && writer != ::getpid() && processGone(writer)) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}

}  // namespace

void writeFileAtomically(const fs::path& file, std::string_view bytes) {
  // Unique per process and per write, so two writes never share a temporary.
  static std::atomic<unsigned> writeCount{0};
  fs::path temporary = file;
  temporary += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(writeCount++);
  const auto failed = [&](const std::string& why) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    return AtomicWriteError(why);
  };
  std::FILE* out = std::fopen(temporary.c_str(), "wb");
  if (!out) throw failed("cannot create " + temporary.string() + " (" + std::strerror(errno) + ")");
  int error = 0;
  const auto step = [&error](bool done) {
    if (!done && error == 0) error = errno;
    return done;
  };
  const bool written = step(std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size()) &&
                       step(std::fflush(out) == 0) && step(::fsync(::fileno(out)) == 0);
  const bool closed = step(std::fclose(out) == 0);
  if (!written || !closed) throw failed("writing " + temporary.string() + " failed (" + std::strerror(error) + ")");
  std::error_code ec;
  fs::rename(temporary, file, ec);
  if (ec) throw failed(ec.message());
  removeStaleTemporaries(file);
}

}  // namespace hgrid
