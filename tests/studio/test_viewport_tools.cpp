// The viewport's tools (widgets/viewport_tool.h) driven on a viewport of
// their own (viewport_bench.h), checked on the intents they emit: the S
// scale and the gizmo's scale, a drag along a gizmo axis and on its centre,
// orbit, pan, dolly and the wheel, a release that went elsewhere, a quick
// flick answered by a late pick, and a new scene dropping what was going on.
#include <catch2/catch.hpp>

#include <QFocusEvent>

#include <cmath>
#include <regex>

#include <glm/geometric.hpp>

#include "viewport_bench.h"

namespace hgrid::studio {
namespace {

using test::ViewportBench;

constexpr SceneObjectId kBig = 0, kSmall = 1;  // the bench's spheres: radius 1 at the origin, 0.4 up right

std::vector<std::string> transforms(const std::vector<std::string>& log) {
  std::vector<std::string> only;
  for (const std::string& line : log)
    if (line.starts_with("transforms")) only.push_back(line);
  return only;
}

// The interaction numbers of the log's transforms, in order, each once.
std::vector<int> interactions(const std::vector<std::string>& log) {
  std::vector<int> seen;
  const std::regex number("transforms #([0-9]+)");
  for (const std::string& line : log) {
    std::smatch m;
    if (std::regex_search(line, m, number) && (seen.empty() || seen.back() != std::stoi(m[1])))
      seen.push_back(std::stoi(m[1]));
  }
  return seen;
}

}  // namespace

TEST_CASE("viewport tools: S scales with the mouse, a click keeps it, Esc and a right click cancel",
          "[studio][viewport][tools]") {
  ViewportBench b;
  b.click(b.centreOf(kBig));
  REQUIRE(b.take() == std::vector<std::string>{"select [ 0 ]"});
  const QPointF start(200, 150);
  const float original = b.scene.find(kBig)->transform.scale.x;

  b.cursorTo(start);
  b.key(Qt::Key_S);
  b.moves(start, start + QPointF(150, -40), 3);  // no button held: the scale follows the mouse
  b.release(start + QPointF(150, -40));          // a release alone does not end it
  b.move(start + QPointF(150, 0));
  CHECK(b.scene.find(kBig)->transform.scale.x == Approx(original * std::exp(1.0f)));
  b.click(start + QPointF(150, 0));  // kept
  b.move(start + QPointF(300, 0));   // and over: the mouse no longer scales
  auto log = b.take();
  CHECK(transforms(log).size() == 4);
  CHECK(interactions(log).size() == 1);
  const float kept = b.scene.find(kBig)->transform.scale.x;
  CHECK(kept == Approx(original * std::exp(1.0f)));

  b.cursorTo(start);
  b.key(Qt::Key_S);
  b.moves(start, start - QPointF(75, 0), 2);
  CHECK(b.scene.find(kBig)->transform.scale.x == Approx(kept * std::exp(-0.5f)));
  b.key(Qt::Key_Escape);
  CHECK(b.scene.find(kBig)->transform.scale.x == Approx(kept));

  b.cursorTo(start);
  b.key(Qt::Key_S);
  b.moves(start, start + QPointF(60, 0), 2);
  b.click(start + QPointF(60, 0), Qt::RightButton);
  CHECK(b.scene.find(kBig)->transform.scale.x == Approx(kept));
  b.move(start + QPointF(90, 0));
  log = b.take();
  CHECK(interactions(log).size() == 2);  // one per scale begun
  CHECK(log.back().find(ViewportBench::vec(glm::vec3(kept))) != std::string::npos);  // the last one puts it back

  b.view.setSelection({});
  b.key(Qt::Key_S);  // nothing selected: nothing to scale
  b.move(start + QPointF(120, 0));
  CHECK(b.take().empty());
}

TEST_CASE("viewport tools: Shift + drag on the gizmo's centre scales until the button is released",
          "[studio][viewport][tools]") {
  ViewportBench b;
  b.click(b.centreOf(kBig));
  b.take();
  const QPointF p = b.onGizmo(GizmoPart::Centre, glm::vec3(0.0f));
  b.drag(p, p + QPointF(150, 30), Qt::LeftButton, Qt::ShiftModifier);
  CHECK(b.scene.find(kBig)->transform.scale.x == Approx(std::exp(1.0f)));
  CHECK(b.scene.find(kBig)->transform.translation == glm::vec3(0.0f));
  b.move(p);  // released: nothing follows
  CHECK(interactions(b.take()) == std::vector<int>{1});
}

TEST_CASE("viewport tools: a drag on a gizmo axis moves along it, on the centre in the image's plane",
          "[studio][viewport][tools]") {
  ViewportBench b;
  b.click(b.centreOf(kBig));
  b.take();
  const QPointF x = b.onGizmo(GizmoPart::AxisX, glm::vec3(0.0f));
  b.drag(x, x + QPointF(40, -30));
  const glm::vec3 alongX = b.scene.find(kBig)->transform.translation;
  CHECK(alongX.x > 0.1f);
  CHECK(alongX.y == 0.0f);
  CHECK(alongX.z == 0.0f);

  // The camera looks along +y: the centre moves in x and z, by the drag's pixels at the centre's depth.
  const QPointF centre = b.onGizmo(GizmoPart::Centre, alongX);
  b.drag(centre, centre + QPointF(-20, 10));
  const glm::vec3 moved = b.scene.find(kBig)->transform.translation - alongX;
  const PinholeCamera camera(b.scene.camera, ViewportBench::kWidth, ViewportBench::kHeight);
  const float perPixel = camera.worldPerPixel(glm::dot(alongX - camera.eye(), camera.forward()));
  CHECK(moved.x == Approx(-20.0f * perPixel));
  CHECK(moved.y == Approx(0.0f).margin(1e-6));
  CHECK(moved.z == Approx(-10.0f * perPixel));
  CHECK(interactions(b.take()) == std::vector<int>{1, 2});
}

TEST_CASE("viewport tools: middle drag orbits, Shift pans, Ctrl or Alt + right dollies, the wheel dollies",
          "[studio][viewport][tools]") {
  ViewportBench b;
  const Camera original = b.scene.camera;
  const float distance = glm::length(original.from - original.at);
  const QPointF p(150, 120);

  b.drag(p, p + QPointF(40, -10), Qt::MiddleButton);
  CHECK(b.scene.camera.at == original.at);
  CHECK(glm::length(b.scene.camera.from - b.scene.camera.at) == Approx(distance));
  CHECK_FALSE(b.scene.camera.from == original.from);
  b.drag(p, p + QPointF(-40, 10), Qt::LeftButton, Qt::AltModifier);  // the same orbit back
  CHECK(glm::length(b.scene.camera.from - original.from) < 1e-3f);
  CHECK(b.take().size() == 8);  // a camera per move; no undo step, no transforms

  const Camera beforePan = b.scene.camera;
  b.drag(p, p + QPointF(20, 0), Qt::MiddleButton, Qt::ShiftModifier);
  CHECK(glm::length((b.scene.camera.from - beforePan.from) - (b.scene.camera.at - beforePan.at)) < 1e-5f);
  CHECK_FALSE(b.scene.camera.at == beforePan.at);

  const auto distanceNow = [&] { return glm::length(b.scene.camera.from - b.scene.camera.at); };
  float d = distanceNow();
  b.drag(p, p + QPointF(0, -30), Qt::MiddleButton, Qt::ControlModifier);  // up: closer
  CHECK(distanceNow() < d);
  d = distanceNow();
  b.drag(p, p + QPointF(0, 30), Qt::RightButton, Qt::AltModifier);  // down: farther
  CHECK(distanceNow() > d);
  d = distanceNow();
  QWheelEvent wheel(p, b.view.mapToGlobal(p), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                    Qt::NoScrollPhase, false);
  QApplication::sendEvent(&b.view, &wheel);
  CHECK(distanceNow() == Approx(d * 0.85f));

  b.take();
  b.drag(p, p + QPointF(30, 30), Qt::RightButton);  // a right drag alone does nothing
  CHECK(b.take().empty());
}

TEST_CASE("viewport tools: a drag whose release went elsewhere ends at the next move", "[studio][viewport][tools]") {
  ViewportBench b;
  const QPointF p = b.centreOf(kBig);
  b.press(p);
  b.moves(p, p + QPointF(20, 0), 2);
  b.buttons = Qt::NoButton;  // a dialog took the release
  b.move(p + QPointF(30, 0));
  b.move(p + QPointF(40, 0));
  const auto log = b.take();
  CHECK(transforms(log).size() == 2);
  b.drag(b.centreOf(kBig), b.centreOf(kBig) + QPointF(0, 10));  // the next drag is a step of its own
  CHECK(interactions(b.take()) == std::vector<int>{2});
}

TEST_CASE("viewport tools: a flick released before the pick's answer moves in one step when it comes",
          "[studio][viewport][tools]") {
  ViewportBench b;
  b.deferPicks = true;
  const QPointF p = b.centreOf(kSmall);
  b.press(p);
  b.move(p + QPointF(25, 0));
  b.release(p + QPointF(25, 0));
  CHECK(b.take().empty());  // nothing before the answer
  b.answerPicks();
  const auto log = b.take();
  REQUIRE(log.size() == 2);
  CHECK(log[0] == "select [ 1 ]");
  CHECK(transforms(log).size() == 1);
  CHECK(b.scene.find(kSmall)->transform.translation.x > 1.6f);

  // A click answered late selects; a new scene before the answer drops it.
  b.click(b.centreOf(kBig));
  b.answerPicks();
  CHECK(b.take() == std::vector<std::string>{"select [ 0 ]"});
  b.click(b.centreOf(kSmall));
  b.view.setScene(&b.scene);
  b.answerPicks();
  CHECK(b.take().empty());
}

TEST_CASE("viewport tools: losing the focus cancels a drag, not a press waiting for its pick",
          "[studio][viewport][tools]") {
  ViewportBench b;
  const QPointF p = b.centreOf(kBig);
  b.press(p);
  b.moves(p, p + QPointF(30, 0), 2);
  QFocusEvent out(QEvent::FocusOut, Qt::ActiveWindowFocusReason);
  QApplication::sendEvent(&b.view, &out);
  CHECK(b.scene.find(kBig)->transform.translation == glm::vec3(0.0f));
  b.release(p + QPointF(30, 0));

  b.deferPicks = true;
  b.press(b.centreOf(kSmall));
  QApplication::sendEvent(&b.view, &out);
  b.answerPicks();
  b.moves(b.centreOf(kSmall), b.centreOf(kSmall) + QPointF(30, 0), 2);
  b.release(b.centreOf(kSmall) + QPointF(30, 0));
  CHECK(b.scene.find(kSmall)->transform.translation.x > 1.6f);
}

}  // namespace hgrid::studio
