#include "studio_test_support.h"

#include <QThread>

#include <cmath>

#include "accel/brute_force.h"
#include "main_window.h"
#include "render/pinhole_camera.h"
#include "scene/scene_shapes.h"
#include "session_host.h"
#include "viewport_widget.h"

namespace hgrid::test {

bool waitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  QElapsedTimer clock;
  clock.start();
  while (!done()) {
    if (clock.elapsed() > timeout.count()) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 20);
    QThread::msleep(2);
  }
  return true;
}

std::optional<PixelHit> hitAtPixel(const Scene& scene, int x, int y, int width, int height) {
  const SceneGeometryView view = buildGeometry(scene);
  auto brute = makeAccelerator(AccelKind::Brute);
  brute->build(view.geometry);
  brute->commit();
  const PinholeCamera camera(scene.camera, width, height);
  const Ray ray = camera.ray(float(x) + 0.5f, float(y) + 0.5f);
  Hit hit;
  if (!brute->intersect(ray, hit)) return std::nullopt;
  const glm::vec3 point = ray.origin + hit.t * ray.direction;
  return PixelHit{scene.objects[view.objectIndex[hit.object]].id, hit.t,
                  glm::dot(point - camera.eye(), camera.forward())};
}

Image renderFromScratch(const Scene& scene, const RenderOptions& options) {
  const SceneGeometryView view = buildGeometry(scene);
  auto accel = makeAccelerator(scene.settings.accel, scene.settings.accelSettings);
  accel->build(view.geometry);
  accel->commit();
  return render(scene, view, *accel, options);
}

ImageDifference compareImages(const Image& a, const Image& b, float tolerance) {
  ImageDifference d;
  if (a.width != b.width || a.height != b.height) return {INFINITY, 1.0};
  std::size_t over = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const glm::vec3 diff = glm::abs(a.pixels[i] - b.pixels[i]);
    const float m = std::max({diff.x, diff.y, diff.z});
    d.largest = std::max(d.largest, m);
    if (m > tolerance) ++over;
  }
  d.fractionOver = double(over) / double(std::max<std::size_t>(1, a.pixels.size()));
  return d;
}

std::shared_ptr<const Frame> waitForConvergedFrame(studio::MainWindow& window) {
  std::shared_ptr<const Frame> idle;
  waitFor([&] {
    idle = window.session().session().waitUntilIdle(std::chrono::milliseconds(5));
    return idle && idle->converged && window.viewport()->frame() == idle;
  });
  return idle;
}

QPoint widgetPosOfPixel(studio::MainWindow& window, int x, int y) {
  const auto& frame = window.viewport()->frame();
  const QRectF target = window.viewport()->imageRect();
  const double scale = target.width() / frame->image.width;
  return QPoint(int(std::floor(target.left() + (x + 0.5) * scale)), int(std::floor(target.top() + (y + 0.5) * scale)));
}

}  // namespace hgrid::test
