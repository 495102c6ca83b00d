// Helpers of the studio's tests: waiting on the event loop for a condition,
// the oracle a pick and a drag are checked against (brute force over the
// document's scene), a from-scratch render to compare frames with, and a
// small shown window to drive.
#pragma once

#include <catch2/catch.hpp>

#include <QAbstractButton>
#include <QApplication>
#include <QMessageBox>
#include <QTimer>
#include <QTest>
#include <QElapsedTimer>
#include <QPoint>

#include <chrono>
#include <functional>
#include <optional>

#include "main_window.h"
#include "render/progressive_renderer.h"
#include "render/render_session.h"
#include "scene/builtin_scenes.h"
#include "scene/scene.h"
#include "studio_folders.h"
#include "viewport_widget.h"

class QWidget;

namespace hgrid::test {

// Processes events until `done` holds or the timeout passes; returns `done()`.
bool waitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout = std::chrono::seconds(60));

// The object and distance the ray through pixel (x + 0.5, y + 0.5) of a
// width x height image of the scene's camera hits first (brute force).
struct PixelHit {
  SceneObjectId id = 0;
  float t = 0.0f;
  float depth = 0.0f;  // along the view axis
};
std::optional<PixelHit> hitAtPixel(const Scene& scene, int x, int y, int width, int height);

// The scene rendered from scratch with these options (the CLI's render path).
Image renderFromScratch(const Scene& scene, const RenderOptions& options);

// The largest per-channel difference and the fraction of pixels differing by more than `tolerance`.
struct ImageDifference {
  float largest = 0.0f;
  double fractionOver = 0.0;
};
ImageDifference compareImages(const Image& a, const Image& b, float tolerance);

// Waits until the window's session is idle and its viewport shows that frame.
std::shared_ptr<const Frame> waitForConvergedFrame(studio::MainWindow& window);

// The widget position of the centre of render pixel (x, y) in the viewport.
QPoint widgetPosOfPixel(studio::MainWindow& window, int x, int y);

// Answers every message box that comes up with `button`, counting them.
// (each tick is delivered in the innermost event loop: the box's own).
class BoxAnswerer {
 public:
  explicit BoxAnswerer(QMessageBox::StandardButton button) {
    QObject::connect(&m_timer, &QTimer::timeout, [this, button] {
      if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
        ++asked;
        lastText = box->text();
        box->button(button)->click();
      }
    });
    m_timer.start(10);
  }
  int asked = 0;
  QString lastText;

 private:
  QTimer m_timer;
};

// This test binary as a window's import worker, as the studio names its own
// executable (studio_test_main.cpp answers --import-worker).
inline ImportWorker thisBinaryAsImportWorker() {
  return {QCoreApplication::applicationFilePath().toStdString(), {}};
}

// A small window on the sphereflake, rendering few samples so that tests converge quickly.
struct Studio {
  explicit Studio(Scene scene = makeBuiltinScene("sphereflake:2"), QString filePath = {})
      : window(std::move(scene), std::move(filePath)) {
    window.setImportWorker(thisBinaryAsImportWorker());
    RenderOptions options = window.document().renderOptions();
    options.spp = 2;
    window.document().setRenderOptions(options);
    window.document().undoStack()->clear();
    window.resize(900, 600);
    window.show();
    REQUIRE(QTest::qWaitForWindowExposed(&window));
    // The render size follows the viewport: wait for a frame at its size.
    REQUIRE(waitFor([&] {
      const auto& f = window.viewport()->frame();
      const QSize want = window.viewport()->wantedRenderSize();
      return f && f->image.width == want.width() && f->image.height == want.height();
    }));
  }
  studio::SceneDocument& doc() { return window.document(); }
  studio::ViewportWidget* viewport() { return window.viewport(); }
  int width() { return viewport()->frame()->image.width; }
  int height() { return viewport()->frame()->image.height; }

  studio::MainWindow window;
};

}  // namespace hgrid::test
