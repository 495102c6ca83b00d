// The render session's frame board (render/frame_board.h): a frame its last
// reader has let go is reused, its image's storage kept and everything else
// as a new frame's; a frame a reader holds is never written again, also
// while a reader thread takes and drops frames as the viewport does; and a
// frame may outlive its board.
#include <catch2/catch.hpp>

#include <atomic>
#include <thread>

#include "render/frame_board.h"

using namespace hgrid;

namespace {

// Publish a frame whose every pixel is its number (the worker's part).
void publishNumbered(FrameBoard& board, int width = 64, int height = 32) {
  const std::shared_ptr<Frame> frame = board.next();
  frame->image.width = width;
  frame->image.height = height;
  frame->image.pixels.assign(std::size_t(width) * std::size_t(height), glm::vec3(float(frame->number)));
  frame->blockSize = 4;
  board.addError("test", "an error");
  board.publish(frame);
}

// Every pixel of the frame holds its number.
bool consistent(const Frame& frame) {
  for (const glm::vec3& p : frame.image.pixels)
    if (p != glm::vec3(float(frame.number))) return false;
  return !frame.image.pixels.empty();
}

}  // namespace

TEST_CASE("Frame board: a frame no reader holds is reused, storage kept, fields new", "[session][frames]") {
  FrameBoard board;
  publishNumbered(board);
  const glm::vec3* storage = board.latest()->image.pixels.data();
  publishNumbered(board);  // frame 1 is let go: a spare now
  const std::shared_ptr<Frame> reused = board.next();
  CHECK(reused->image.pixels.data() == storage);
  CHECK(reused->number == 3);
  CHECK(reused->error.empty());
  CHECK(reused->blockSize == 1);
  CHECK(reused->editSeq == 0);
  CHECK(reused->levels.empty());
}

TEST_CASE("Frame board: a frame a reader holds is never written again", "[session][frames]") {
  FrameBoard board;
  publishNumbered(board);
  const std::shared_ptr<const Frame> held = board.latest();
  const std::vector<glm::vec3> before = held->image.pixels;
  for (int i = 0; i < 20; ++i) {
    publishNumbered(board);
    CHECK(board.latest()->image.pixels.data() != held->image.pixels.data());
  }
  CHECK(held->number == 1);
  CHECK(held->image.pixels == before);
  CHECK(held->error == "test: an error");
}

TEST_CASE("Frame board: a reader thread only ever sees whole frames", "[session][frames]") {
  FrameBoard board;
  std::atomic<bool> done{false};
  std::atomic<int> seen{0}, torn{0};
  std::thread reader([&] {
    while (!done.load()) {
      const std::shared_ptr<const Frame> frame = board.latest();
      if (!frame) continue;
      ++seen;
      if (!consistent(*frame)) ++torn;
    }
  });
  // Until the reader has looked at many frames, however late it starts.
  for (int i = 0; (i < 3000 || seen.load() < 500) && i < 10000000; ++i) publishNumbered(board, 32, 16);
  done = true;
  reader.join();
  CHECK(seen.load() >= 500);
  CHECK(torn.load() == 0);
}

TEST_CASE("Frame board: a frame outlives its board", "[session][frames]") {
  std::shared_ptr<const Frame> kept;
  {
    FrameBoard board;
    publishNumbered(board);
    kept = board.latest();
    publishNumbered(board);
  }
  CHECK(kept->number == 1);
  CHECK(consistent(*kept));
  kept.reset();  // goes to the spares of a board that is gone: nothing to check but that it does not crash
}
