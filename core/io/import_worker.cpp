#include "io/import_worker.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "io/imported_scene_codec.h"

extern char** environ;

namespace hgrid {

namespace {

// The child's answer is a sequence of frames: a tag, a 64-bit length, the
// payload.
enum class Tag : char { Progress = 'P', Scene = 'S', Error = 'E' };
constexpr std::size_t kHeaderSize = 1 + sizeof(std::uint64_t);
// The parent asks the callback this often while the child is silent, so a
// Cancel stops a reader that reports nothing.
constexpr int kPollMs = 100;
// Progress forwarded from the child stops short of 1: decoding and building
// the BVHs follow in the parent.
constexpr float kChildShare = 0.95f;

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& reason) {
  throw ImportError(file.string() + ": " + reason);
}

// ---- the child ------------------------------------------------------------

bool writeAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes.remove_prefix(std::size_t(n));
  }
  return true;
}

bool writeFrame(Tag tag, std::string_view payload) {
  std::string frame(1, char(tag));
  const std::uint64_t size = payload.size();
  frame.append(reinterpret_cast<const char*>(&size), sizeof size);
  frame.append(payload);
  return writeAll(STDOUT_FILENO, frame);
}

int importAndAnswer(const std::filesystem::path& file, bool computeNormals) {
  ::signal(SIGPIPE, SIG_IGN);  // a parent gone: write fails and we exit
  ImportOptions options;  // no worker: this process is the worker, it imports here
  options.computeMissingNormals = computeNormals;
  bool written = true;
  options.progress = [&written](float fraction) {
    written = written && writeFrame(Tag::Progress, {reinterpret_cast<const char*>(&fraction), sizeof fraction});
    return written;  // nobody listens any more: stop
  };
  try {
    const ImportedScene scene = importScene(file, options);
    return writeFrame(Tag::Scene, encodeImportedScene(scene)) ? 0 : 1;
  } catch (const ImportError& e) {
    return writeFrame(Tag::Error, e.what()) ? 0 : 1;
  } catch (const ImportCancelled&) {
    return 1;  // only a parent that stopped reading cancels
  }
}

// ---- the parent -----------------------------------------------------------

std::string signalName(int signal) {
  const char* name = ::strsignal(signal);
  return "signal " + std::to_string(signal) + (name ? std::string(", ") + name : std::string());
}

// The running child: killed and reaped by the destructor unless it was
// waited for, so every exception path (a cancel, a throwing callback, a
// broken answer) leaves no process behind.
class Child {
 public:
  Child(const ImportWorker& worker, const std::filesystem::path& file, bool computeNormals) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) fail(file, std::string("cannot start the import worker: ") + std::strerror(errno));
    m_out = fds[0];
    std::vector<std::string> args;
    args.push_back(worker.executable.string());
    args.insert(args.end(), worker.arguments.begin(), worker.arguments.end());
    args.emplace_back(kImportWorkerFlag);
    args.push_back(file.string());
    args.emplace_back(computeNormals ? "normals" : "no-normals");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);  // dup2 clears O_CLOEXEC
    const int error = ::posix_spawn(&m_pid, args[0].c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (error != 0) {
      ::close(m_out);
      fail(file, "cannot start the import worker " + args[0] + ": " + std::strerror(error));
    }
  }
  ~Child() {
    ::close(m_out);
    if (m_pid > 0) {
      ::kill(m_pid, SIGKILL);
      int status;
      while (::waitpid(m_pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  int out() const { return m_out; }

  // Reaps the child (its output has ended); the wait status.
  int wait() {
    int status = 0;
    while (::waitpid(m_pid, &status, 0) < 0 && errno == EINTR) {
    }
    m_pid = -1;
    return status;
  }

 private:
  pid_t m_pid = -1;
  int m_out = -1;
};

// Reads frames until the output ends; forwards progress; returns the answer
// frame (tag and payload), or nullopt when the child said nothing final.
std::optional<std::pair<Tag, std::string>> readAnswer(Child& child, const std::filesystem::path& file,
                                                       const ImportOptions& options) {
  std::string buffer;
  std::optional<std::pair<Tag, std::string>> answer;
  float last = 0.0f;
  const auto ask = [&](float fraction) {
    last = std::max(last, std::clamp(fraction, 0.0f, 1.0f) * kChildShare);
    if (options.progress && !options.progress(last)) throw ImportCancelled(file.string() + ": import cancelled");
  };
  char chunk[1 << 16];
  for (;;) {
    pollfd p{child.out(), POLLIN, 0};
    const int ready = ::poll(&p, 1, kPollMs);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) {
      ask(last);
      continue;
    }
    const ssize_t n = ::read(child.out(), chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return answer;  // end of output (or a broken pipe): the child is done
    buffer.append(chunk, std::size_t(n));
    std::size_t at = 0;
    while (buffer.size() - at >= kHeaderSize) {
      std::uint64_t size;
      std::memcpy(&size, buffer.data() + at + 1, sizeof size);
      if (buffer.size() - at - kHeaderSize < size) break;
      const auto tag = Tag(buffer[at]);
      std::string payload = buffer.substr(at + kHeaderSize, size);
      at += kHeaderSize + size;
      if (tag == Tag::Progress && payload.size() == sizeof(float)) {
        float fraction;
        std::memcpy(&fraction, payload.data(), sizeof fraction);
        ask(fraction);
      } else if ((tag == Tag::Scene || tag == Tag::Error) && !answer) {
        answer.emplace(tag, std::move(payload));
      } else {
        fail(file, "the import worker's answer is broken: an unexpected frame");
      }
    }
    buffer.erase(0, at);
  }
}

// Runs the import in `worker`; throws as importScene does.
ImportedScene importSceneInWorker(const ImportWorker& worker, const std::filesystem::path& file,
                                  const ImportOptions& options) {
  Child child(worker, file, options.computeMissingNormals);
  const std::optional<std::pair<Tag, std::string>> answer = readAnswer(child, file, options);
  const int status = child.wait();
  if (WIFSIGNALED(status))
    fail(file, "the importer crashed reading this file (" + signalName(WTERMSIG(status)) +
                   "); the file is likely broken or of a kind the importer mishandles");
  if (!answer)
    fail(file, "the import worker exited with code " + std::to_string(WEXITSTATUS(status)) + " without an answer");
  if (answer->first == Tag::Error) throw ImportError(answer->second);
  ImportedScene scene = decodeImportedScene(answer->second, file);
  if (options.progress && !options.progress(1.0f)) throw ImportCancelled(file.string() + ": import cancelled");
  return scene;
}

}  // namespace

ImportedScene importScene(const std::filesystem::path& file, const ImportOptions& options) {
  // Assimp's own message for a missing file is vague; say it plainly.
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) fail(file, "no such file");
  if (!std::filesystem::is_regular_file(file, ec)) fail(file, "not a regular file");
  // Assimp says only "Unable to open file"; the system says why ("Permission denied").
  errno = 0;
  if (!std::ifstream(file, std::ios::binary)) fail(file, std::string("cannot open: ") + std::strerror(errno));
  if (options.worker) return importSceneInWorker(*options.worker, file, options);
  return importSceneInProcess(file, options);
}

std::optional<int> runImportWorkerIfAsked(int argc, const char* const* argv) {
  if (argc < 2 || argv[1] != kImportWorkerFlag) return std::nullopt;
  const std::string_view normals = argc == 4 ? argv[3] : "";
  if (normals != "normals" && normals != "no-normals") {
    const char usage[] = "usage: PROGRAM --import-worker FILE normals|no-normals\n";
    (void)!::write(STDERR_FILENO, usage, sizeof usage - 1);
    return 2;
  }
  return importAndAnswer(argv[2], normals == "normals");
}

}  // namespace hgrid
