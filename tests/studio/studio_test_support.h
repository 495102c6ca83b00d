// Helpers of the studio's tests: waiting on the event loop for a condition,
// the oracle a pick and a drag are checked against (brute force over the
// document's scene), and a from-scratch render to compare frames with.
#pragma once

#include <QApplication>
#include <QElapsedTimer>
#include <QPoint>

#include <chrono>
#include <functional>
#include <optional>

#include "render/progressive_renderer.h"
#include "render/render_session.h"
#include "scene/scene.h"

class QWidget;

namespace hgrid::studio {
class MainWindow;
}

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

}  // namespace hgrid::test
