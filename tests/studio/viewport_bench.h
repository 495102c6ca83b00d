// A viewport on its own, driven by hand-made mouse and key events: a small
// scene of two spheres, a still frame of it (the scene's camera, the
// widget's size), a pick answered by brute force at once or when the test
// says, and every intent signal written to a log in the order it came. The
// bench plays the main window's part: a selection or a camera asked for is
// set, transforms asked for are applied to the scene.
#pragma once

#include <QApplication>
#include <QKeyEvent>
#include <QMouseEvent>

#include <deque>
#include <map>
#include <string>
#include <vector>

#include "render/pinhole_camera.h"
#include "render/frame.h"
#include "studio_test_support.h"
#include "translate_gizmo.h"
#include "viewport_widget.h"

namespace hgrid::test {

struct ViewportBench {
  static constexpr int kWidth = 400, kHeight = 300;

  Scene scene;
  studio::ViewportWidget view;
  std::vector<std::string> log;
  bool deferPicks = false;
  std::deque<edit::Pick> pendingPicks;
  Qt::MouseButtons buttons;
  std::map<quint64, int> interactions;  // interaction id -> the order it was first seen (0 stays 0)

  ViewportBench() {
    SceneObject a;
    a.name = "a";
    scene.add(a);
    SceneObject b;
    b.name = "b";
    b.transform.translation = {1.6f, 0.0f, 0.8f};
    b.transform.scale = glm::vec3(0.4f);
    scene.add(b);
    view.setScene(&scene);
    view.setPickFunction([this](edit::Pick pick) {
      if (deferPicks)
        pendingPicks.push_back(std::move(pick));
      else
        answer(std::move(pick));
    });
    QObject::connect(&view, &studio::ViewportWidget::cameraChanged, [this](const Camera& c) {
      scene.camera = c;
      log.push_back("camera from " + vec(c.from) + " at " + vec(c.at));
    });
    QObject::connect(&view, &studio::ViewportWidget::selectionRequested, [this](const studio::ObjectIds& ids) {
      std::string s = "select [";
      for (SceneObjectId id : ids) s += " " + std::to_string(id);
      log.push_back(s + " ]");
      view.setSelection(ids);
    });
    QObject::connect(&view, &studio::ViewportWidget::transformsRequested,
                     [this](const studio::ObjectTransforms& transforms, quint64 interaction) {
                       const int order = interaction == 0 ? 0
                                         : interactions.contains(interaction)
                                             ? interactions[interaction]
                                             : (interactions[interaction] = int(interactions.size()) + 1);
                       std::string s = "transforms #" + std::to_string(order);
                       for (const studio::ObjectTransform& t : transforms) {
                         s += " " + std::to_string(t.id) + ": t" + vec(t.transform.translation) + " s" +
                              vec(t.transform.scale);
                         for (SceneObject& o : scene.objects)
                           if (o.id == t.id) o.transform = t.transform;
                       }
                       log.push_back(s);
                     });
    QObject::connect(&view, &studio::ViewportWidget::deleteRequested, [this] { log.push_back("delete"); });
    view.resize(kWidth, kHeight);
    view.show();
    REQUIRE(QTest::qWaitForWindowExposed(&view));
    showFrame();
    QApplication::processEvents();
  }

  static std::string vec(const glm::vec3& v) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.4f %.4f %.4f)", double(v.x), double(v.y), double(v.z));
    return text;
  }

  // A still frame of the scene as it is now, from its camera.
  void showFrame() {
    auto frame = std::make_shared<Frame>();
    frame->image = Image(kWidth, kHeight, glm::vec3(0.2f));
    frame->camera = scene.camera;
    view.showFrame(frame);
  }

  void answer(edit::Pick pick) {
    Scene seen = scene;
    if (pick.camera) seen.camera = *pick.camera;
    const auto hit = hitAtPixel(seen, pick.x, pick.y, pick.width, pick.height);
    pick.done(hit ? std::optional<SceneObjectId>(hit->id) : std::nullopt);
  }
  void answerPicks() {
    while (!pendingPicks.empty()) {
      edit::Pick pick = std::move(pendingPicks.front());
      pendingPicks.pop_front();
      answer(std::move(pick));
    }
  }

  // Where a world point is in the widget (the frame fills it).
  QPointF at(const glm::vec3& world) const {
    const auto p = PinholeCamera(scene.camera, kWidth, kHeight).project(world);
    REQUIRE(p);
    return {p->x, p->y};
  }
  QPointF centreOf(SceneObjectId id) const { return at(scene.find(id)->transform.translation); }

  // A widget position on the gizmo's part (the gizmo of the frame's camera about `centre`).
  QPointF onGizmo(studio::GizmoPart part, const glm::vec3& centre) const {
    const studio::TranslateGizmo gizmo(view.frame()->camera, kWidth, kHeight, view.imageRect(), centre);
    INFO("centre " << vec(centre) << " camera " << vec(view.frame()->camera.from));
    REQUIRE(gizmo.visible());
    const QPointF c = at(centre);
    for (int r = 0; r < 120; ++r)
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
          const QPointF p = c + QPointF(dx, dy);
          if (gizmo.partAt(p) == part) return p;
        }
    FAIL("no pixel on the gizmo's part");
    return {};
  }

  void mouse(QEvent::Type type, const QPointF& pos, Qt::MouseButton button, Qt::KeyboardModifiers modifiers) {
    QMouseEvent event(type, pos, view.mapToGlobal(pos), button, buttons, modifiers);
    QApplication::sendEvent(&view, &event);
  }
  void press(const QPointF& pos, Qt::MouseButton button = Qt::LeftButton, Qt::KeyboardModifiers modifiers = {}) {
    buttons |= button;
    mouse(QEvent::MouseButtonPress, pos, button, modifiers);
  }
  void move(const QPointF& pos, Qt::KeyboardModifiers modifiers = {}) {
    mouse(QEvent::MouseMove, pos, Qt::NoButton, modifiers);
  }
  void release(const QPointF& pos, Qt::MouseButton button = Qt::LeftButton, Qt::KeyboardModifiers modifiers = {}) {
    buttons &= ~Qt::MouseButtons(button);
    mouse(QEvent::MouseButtonRelease, pos, button, modifiers);
  }
  // A move in `steps` equal steps from `from` to `to`.
  void moves(const QPointF& from, const QPointF& to, int steps, Qt::KeyboardModifiers modifiers = {}) {
    for (int i = 1; i <= steps; ++i) move(from + (to - from) * i / steps, modifiers);
  }
  void drag(const QPointF& from, const QPointF& to, Qt::MouseButton button = Qt::LeftButton,
            Qt::KeyboardModifiers modifiers = {}, int steps = 4) {
    press(from, button, modifiers);
    moves(from, to, steps, modifiers);
    release(to, button, modifiers);
  }
  void click(const QPointF& pos, Qt::MouseButton button = Qt::LeftButton, Qt::KeyboardModifiers modifiers = {}) {
    press(pos, button, modifiers);
    release(pos, button, modifiers);
  }
  void key(int key, Qt::KeyboardModifiers modifiers = {}, const QString& text = {}) {
    QKeyEvent event(QEvent::KeyPress, key, modifiers, text);
    QApplication::sendEvent(&view, &event);
  }
  // Puts the cursor at `pos` (where an S scale starts) and lets its move event pass.
  void cursorTo(const QPointF& pos) {
    QCursor::setPos(view.mapToGlobal(pos.toPoint()));
    QApplication::processEvents();
  }

  std::vector<std::string> take() {
    std::vector<std::string> taken;
    taken.swap(log);
    return taken;
  }
};

}  // namespace hgrid::test
