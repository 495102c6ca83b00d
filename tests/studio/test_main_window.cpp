// The studio's window driven as a user drives it (QTest mouse and key
// events, the real render session, no mocks): picking and dragging in the
// viewport against the camera's geometry and a from-scratch render, the
// outliner and property panel in step, overlays where the camera puts them,
// refused input, broken files and unsaved changes.
#include <catch2/catch.hpp>

#include <QAbstractButton>
#include <QAbstractItemModelTester>
#include <QLineEdit>
#include <QMessageBox>
#include <QElapsedTimer>
#include <QPainter>
#include <QScrollBar>
#include <QSortFilterProxyModel>
#include <QComboBox>
#include <QTest>
#include <QTimer>
#include <QTreeView>
#include <QMenu>
#include <QSettings>
#include <QUndoView>

#include <fstream>
#include <set>

#include "document_commands.h"
#include "main_window.h"
#include "number_field.h"
#include "outliner_dock.h"
#include "property_panel.h"
#include "render/pinhole_camera.h"
#include "scene/scene_shapes.h"
#include "scene/builtin_scenes.h"
#include "session_host.h"
#include "studio_settings.h"
#include "studio_test_support.h"
#include "temp_file.h"
#include "test_data.h"
#include "viewport_widget.h"

namespace hgrid::studio {
namespace {

using test::waitFor;

using test::Studio;

// The pixel nearest the projected centre of the scene's largest sphere
// whose ray (brute force) hits that sphere.
std::pair<QPoint, test::PixelHit> pixelOnLargestSphere(Studio& s) {
  const Scene& scene = s.doc().scene();
  const SceneObject* largest = nullptr;
  for (const SceneObject& o : scene.objects)
    if (o.kind == ShapeKind::Sphere && (!largest || o.transform.scale.x > largest->transform.scale.x)) largest = &o;
  REQUIRE(largest);
  const PinholeCamera camera(scene.camera, s.width(), s.height());
  const auto c = camera.project(largest->transform.translation);
  REQUIRE(c);
  for (int r = 0; r < 40; ++r)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const QPoint p(int(c->x) + dx, int(c->y) + dy);
        const auto hit = test::hitAtPixel(scene, p.x(), p.y(), s.width(), s.height());
        if (hit && hit->id == largest->id) return {p, *hit};
      }
  FAIL("no pixel shows the largest sphere");
  return {};
}

// A pixel whose ray hits nothing (the sky), as far as can be from `away`
// (where the gizmo is).
QPoint emptyPixel(Studio& s, QPoint away) {
  std::optional<QPoint> best;
  for (int y = 0; y < s.height(); y += 4)
    for (int x = 0; x < s.width(); x += 4)
      if ((!best || QLineF(QPoint(x, y), away).length() > QLineF(*best, away).length()) &&
          !test::hitAtPixel(s.doc().scene(), x, y, s.width(), s.height()))
        best = QPoint(x, y);
  if (!best) FAIL("every pixel shows an object");
  return *best;
}

// The sphereflake without its floor, so that the grid's box is in view.
Scene flakeWithoutFloor(const char* name = "sphereflake:2") {
  Scene scene = makeBuiltinScene(name);
  std::erase_if(scene.objects, [](const SceneObject& o) { return o.kind != ShapeKind::Sphere; });
  return scene;
}

std::set<SceneObjectId> outlinerSelection(Studio& s) {
  std::set<SceneObjectId> ids;
  auto* view = s.window.outliner()->view();
  for (const QModelIndex& row : view->selectionModel()->selectedRows()) {
    const QVariant id = row.data(OutlinerModel::kIdRole);
    if (id.isValid()) ids.insert(id.value<quint32>());
  }
  return ids;
}

}  // namespace

TEST_CASE("studio: clicking a sphere selects it in the outliner and the panel", "[studio][viewport]") {
  Studio s(flakeWithoutFloor());
  const auto [pixel, hit] = pixelOnLargestSphere(s);
  QTest::mouseClick(s.viewport(), Qt::LeftButton, {}, test::widgetPosOfPixel(s.window, pixel.x(), pixel.y()));
  REQUIRE(waitFor([&] { return s.doc().selection() == ObjectIds{hit.id}; }));
  CHECK(outlinerSelection(s) == std::set<SceneObjectId>{hit.id});
  auto* name = qobject_cast<QLineEdit*>(s.window.propertyPanel()->field("name"));
  REQUIRE(name);
  CHECK(name->text().toStdString() == s.doc().scene().find(hit.id)->name);
  auto* x = qobject_cast<NumberField*>(s.window.propertyPanel()->field("translation.x"));
  CHECK(x->value() == Approx(s.doc().scene().find(hit.id)->transform.translation.x));

  // Ctrl-click on the background adds nothing; a plain click there clears.
  const QPoint sky = emptyPixel(s, pixel);
  const QPoint skyPos = test::widgetPosOfPixel(s.window, sky.x(), sky.y());
  QTest::mouseClick(s.viewport(), Qt::LeftButton, Qt::ControlModifier, skyPos);
  QTest::qWait(QApplication::doubleClickInterval() + 100);  // the next click is not a double click
  CHECK(s.doc().selection() == ObjectIds{hit.id});
  QTest::mouseClick(s.viewport(), Qt::LeftButton, {}, skyPos);
  REQUIRE(waitFor([&] { return s.doc().selection().empty(); }));
  CHECK(outlinerSelection(s).empty());
}

TEST_CASE("studio: dragging a sphere moves it as the camera predicts, the image follows, undo restores",
          "[studio][viewport]") {
  Studio s;
  const Scene original = s.doc().scene();
  const auto [pixel, hit] = pixelOnLargestSphere(s);
  const QPoint from = test::widgetPosOfPixel(s.window, pixel.x(), pixel.y());
  const QPoint by(40, -25);
  QTest::mousePress(s.viewport(), Qt::LeftButton, {}, from);
  QTest::qWait(300);  // the pick's answer
  for (int step = 1; step <= 10; ++step) {
    QTest::mouseMove(s.viewport(), from + by * step / 10);
    QApplication::processEvents();
  }
  QTest::mouseRelease(s.viewport(), Qt::LeftButton, {}, from + by);
  REQUIRE(waitFor([&] { return s.doc().undoStack()->count() == 1; }));
  CHECK(s.doc().selection() == ObjectIds{hit.id});

  // In the plane through the picked point, parallel to the image.
  const PinholeCamera camera(original.camera, s.width(), s.height());
  const double toRender = s.width() / s.viewport()->imageRect().width();
  const float perPixel = camera.worldPerPixel(hit.depth) * float(toRender);
  const glm::vec3 predicted = (float(by.x()) * camera.right() - float(by.y()) * camera.up()) * perPixel;
  const glm::vec3 moved =
      s.doc().scene().find(hit.id)->transform.translation - original.find(hit.id)->transform.translation;
  CHECK(glm::length(moved - predicted) <= 1.5f * perPixel);

  // The converged frame equals a from-scratch render of the edited scene.
  const auto frame = test::waitForConvergedFrame(s.window);
  REQUIRE(frame);
  const RenderOptions options = s.doc().sessionRenderOptions();
  const auto edited = test::compareImages(frame->image, test::renderFromScratch(s.doc().scene(), options), 1e-3f);
  CHECK(edited.fractionOver < 1e-3);

  // Undo puts the sphere and the image back.
  s.doc().undoStack()->undo();
  CHECK(s.doc().scene() == original);
  const auto back = test::waitForConvergedFrame(s.window);
  REQUIRE(back);
  const auto restored = test::compareImages(back->image, test::renderFromScratch(original, options), 1e-3f);
  CHECK(restored.fractionOver < 1e-3);
}

TEST_CASE("studio: a second button cancels a drag, a new scene drops it", "[studio][viewport]") {
  Studio s;
  const Scene original = s.doc().scene();
  const auto [pixel, hit] = pixelOnLargestSphere(s);
  const QPoint from = test::widgetPosOfPixel(s.window, pixel.x(), pixel.y());
  const auto startDrag = [&] {
    QTest::mousePress(s.viewport(), Qt::LeftButton, {}, from);
    QTest::qWait(300);  // the pick's answer
    for (int step = 1; step <= 5; ++step) QTest::mouseMove(s.viewport(), from + QPoint(8 * step, 0));
    REQUIRE(waitFor([&] { return s.doc().undoStack()->count() == 1; }));
    REQUIRE_FALSE(s.doc().scene() == original);
  };
  startDrag();
  QTest::mousePress(s.viewport(), Qt::RightButton, Qt::NoModifier, from + QPoint(40, 0));  // Esc's job too
  CHECK(s.doc().scene() == original);
  CHECK(s.doc().undoStack()->count() == 0);
  QTest::mouseRelease(s.viewport(), Qt::RightButton, Qt::NoModifier, from + QPoint(40, 0));
  QTest::mouseRelease(s.viewport(), Qt::LeftButton, Qt::NoModifier, from + QPoint(40, 0));

  QTest::qWait(QApplication::doubleClickInterval() + 100);
  startDrag();
  const Scene other = makeBuiltinScene("sphereflake:1");  // the same ids, other objects
  s.doc().replace(other, {});
  QTest::mouseMove(s.viewport(), from + QPoint(60, 10));
  QTest::mouseRelease(s.viewport(), Qt::LeftButton, {}, from + QPoint(60, 10));
  QApplication::processEvents();
  CHECK(s.doc().scene() == other);
  CHECK(s.doc().undoStack()->count() == 0);
}

TEST_CASE("studio: the physical box's corners land where the camera puts them", "[studio][overlay]") {
  Studio s(flakeWithoutFloor());
  const auto frame = test::waitForConvergedFrame(s.window);
  REQUIRE(frame);
  REQUIRE(frame->overlay);
  const Aabb box = frame->overlay->physical;
  QVector<QLineF> lines;
  appendBoxEdges(lines, box, frame->camera, frame->image.width, frame->image.height, s.viewport()->imageRect());
  REQUIRE(lines.size() > 0);
  const PinholeCamera camera(frame->camera, frame->image.width, frame->image.height);
  const QRectF target = s.viewport()->imageRect();
  const double scale = target.width() / frame->image.width;
  int matched = 0;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 corner{(i & 1) ? box.hi.x : box.lo.x, (i & 2) ? box.hi.y : box.lo.y, (i & 4) ? box.hi.z : box.lo.z};
    const auto p = camera.project(corner);
    if (!p) continue;
    const QPointF expected(target.left() + p->x * scale, target.top() + p->y * scale);
    bool found = false;
    for (const QLineF& l : lines)
      found = found || QLineF(l.p1(), expected).length() < 0.5 || QLineF(l.p2(), expected).length() < 0.5;
    CHECK(found);
    matched += found;
  }
  CHECK(matched >= 4);
}

TEST_CASE("studio: toggling an overlay changes the painted image only where the overlay is", "[studio][overlay]") {
  Studio s(flakeWithoutFloor());
  s.window.action("overlayPhysical")->setChecked(false);
  s.window.action("overlayLogical")->setChecked(false);
  s.window.action("overlayVoxels")->setChecked(false);
  const auto frame = test::waitForConvergedFrame(s.window);
  REQUIRE(frame);
  const QImage without = s.viewport()->grab().toImage();
  s.window.action("overlayPhysical")->setChecked(true);
  const QImage with = s.viewport()->grab().toImage();
  REQUIRE(with.size() == without.size());
  // Where the overlay is: the box's edges, painted alone on a blank image.
  QImage mask(with.size(), QImage::Format_ARGB32);
  mask.fill(Qt::transparent);
  {
    QPainter p(&mask);
    QVector<QLineF> lines;
    appendBoxEdges(lines, frame->overlay->physical, frame->camera, frame->image.width, frame->image.height,
                   s.viewport()->imageRect());
    QPen pen(Qt::black, 5.0);  // wider than the overlay's 2-pixel pen
    pen.setCosmetic(true);
    p.setPen(pen);
    p.drawLines(lines);
  }
  int changed = 0, changedOutside = 0;
  for (int y = 0; y < with.height(); ++y)
    for (int x = 0; x < with.width(); ++x)
      if (with.pixel(x, y) != without.pixel(x, y)) {
        ++changed;
        if (qAlpha(mask.pixel(x, y)) == 0) ++changedOutside;
      }
  CHECK(changed > 100);
  CHECK(changedOutside == 0);
  s.window.action("overlayPhysical")->setChecked(false);
  CHECK(s.viewport()->grab().toImage() == without);
}

TEST_CASE("studio: the voxel overlay paints a busy level and marks the selection's cells", "[studio][overlay]") {
  Scene scene = flakeWithoutFloor("sphereflake");
  scene.settings.accelSettings.resolution = 160;  // tens of thousands of occupied leaves
  Studio s(std::move(scene));
  s.window.action("overlayVoxels")->setChecked(true);
  s.doc().setSelection({s.doc().scene().objects[0].id});
  const auto frame = test::waitForConvergedFrame(s.window);
  REQUIRE(frame);
  REQUIRE(frame->overlay);
  std::uint64_t busiest = 0;
  for (const GridOverlayLevel& level : frame->overlay->levels) busiest = std::max(busiest, level.occupiedCount);
  CHECK(busiest > 10000);
  CHECK(frame->overlay->selectedLevel >= 0);
  // The frame's cells of the selection are the structure's: the same scene
  // built afresh with the same settings gives the same overlay.
  const SceneGeometryView view = buildGeometry(s.doc().scene());
  const auto structure = makeAccelerator(s.doc().scene().settings.accel, s.doc().scene().settings.accelSettings);
  structure->build(view.geometry);
  structure->commit();
  const auto expected = structure->overlay(1u << 16, GeometryId(0));  // object 0 is the first, geometry id 0
  REQUIRE(expected);
  REQUIRE(expected->levels.size() == frame->overlay->levels.size());
  CHECK(expected->selectedLevel == frame->overlay->selectedLevel);
  for (std::size_t l = 0; l < expected->levels.size(); ++l) {
    const auto& want = expected->levels[l].selectedCells;
    const auto& got = frame->overlay->levels[l].selectedCells;
    REQUIRE(want.size() == got.size());
    for (std::size_t c = 0; c < want.size(); ++c) CHECK((want[c].lo == got[c].lo && want[c].hi == got[c].hi));
    CHECK(expected->levels[l].occupiedCount == frame->overlay->levels[l].occupiedCount);
  }
  s.viewport()->grab();
  WARN("voxel overlay, every level (the busiest " << busiest << " occupied cells): "
                                                   << s.viewport()->overlayPainter().voxelSegmentCount()
                                                   << " segments painted in "
                                                   << s.viewport()->overlayPainter().lastPaintMs() << " ms");
  CHECK(s.viewport()->overlayPainter().voxelSegmentCount() > 0);
}

TEST_CASE("studio: the voxel overlay of the sphereflake as it loads, its busiest level alone", "[studio][overlay]") {
  Studio s(makeBuiltinScene("sphereflake"));
  s.window.action("overlayVoxels")->setChecked(true);
  const auto frame = test::waitForConvergedFrame(s.window);
  REQUIRE(frame);
  REQUIRE(frame->overlay);
  int busiest = 0;
  for (const GridOverlayLevel& level : frame->overlay->levels)
    if (level.occupiedCount > frame->overlay->levels[std::size_t(busiest)].occupiedCount) busiest = level.level;
  OverlayOptions options = s.viewport()->overlayOptions();
  options.voxelLevel = busiest;
  s.viewport()->setOverlayOptions(options);
  s.viewport()->grab();
  CHECK(s.viewport()->overlayPainter().voxelSegmentCount() > 0);
  WARN("sphereflake level " << busiest << ": " << frame->overlay->levels[std::size_t(busiest)].occupiedCount
                            << " occupied cells, " << s.viewport()->overlayPainter().voxelSegmentCount()
                            << " segments, painted in " << s.viewport()->overlayPainter().lastPaintMs() << " ms");
}

TEST_CASE("studio: the outliner model passes QAbstractItemModelTester and the views select each other",
          "[studio][outliner]") {
  Studio s;
  auto* model = s.window.outliner()->model();
  QAbstractItemModelTester tester(model, QAbstractItemModelTester::FailureReportingMode::Fatal);
  CHECK(model->rowCount() >= 1);
  // Edits the tester watches: a delete, an undo, a rename, a reset.
  pushDelete(s.doc(), {s.doc().scene().objects[3].id});
  s.doc().undoStack()->undo();
  pushRename(s.doc(), s.doc().scene().objects[1].id, "outlined");
  CHECK(model->data(model->indexOf(s.doc().scene().objects[1].id)).toString() == "outlined");

  // Outliner -> document, viewport and panel.
  const SceneObjectId id = s.doc().scene().objects[2].id;
  auto* view = s.window.outliner()->view();
  view->selectionModel()->select(static_cast<QSortFilterProxyModel*>(view->model())->mapFromSource(model->indexOf(id)),
                                 QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
  CHECK(s.doc().selection() == ObjectIds{id});
  CHECK(qobject_cast<QLineEdit*>(s.window.propertyPanel()->field("name"))->text().toStdString() ==
        s.doc().scene().find(id)->name);
  // Document (as the viewport sets it) -> outliner.
  const SceneObjectId other = s.doc().scene().objects[4].id;
  s.doc().setSelection({other});
  CHECK(outlinerSelection(s) == std::set<SceneObjectId>{other});
  // Inline rename through the model is an undo step.
  const int steps = s.doc().undoStack()->count();
  model->setData(model->indexOf(other), "inline");
  CHECK(s.doc().scene().find(other)->name == "inline");
  CHECK(s.doc().undoStack()->count() == steps + 1);
  // The filter keeps matching rows only, and hiding a selected row does not deselect it.
  s.doc().setSelection({id});
  s.window.outliner()->filter()->setText("inline");
  CHECK(s.doc().selection() == ObjectIds{id});
  int visible = 0;
  for (int g = 0; g < view->model()->rowCount(); ++g) visible += view->model()->rowCount(view->model()->index(g, 0));
  CHECK(visible == 1);
}

TEST_CASE("studio: the outliner holds the 7,381 spheres lazily and scrolls through them", "[studio][outliner]") {
  Studio s(makeBuiltinScene("sphereflake"));
  auto* view = s.window.outliner()->view();
  auto* model = s.window.outliner()->model();
  REQUIRE(model->rowCount() == 2);  // spheres, triangles
  CHECK(model->rowCount(model->index(0, 0)) == 7381);
  CHECK(view->findChildren<QWidget*>().size() < 50);  // no widget per row
  // Page through the list, painting each page (the time is reported, not asserted).
  QElapsedTimer clock;
  clock.start();
  int pages = 0;
  auto* bar = view->verticalScrollBar();
  for (int v = 0; v <= bar->maximum(); v += bar->pageStep(), ++pages) {
    bar->setValue(v);
    view->viewport()->repaint();
  }
  WARN("outliner: " << pages << " pages of the 7,381 spheres painted in " << clock.elapsed() << " ms");
  CHECK(pages > 50);
  // The last sphere is reachable and names itself.
  const QModelIndex last = model->indexOf(s.doc().scene().objects[7380].id);
  CHECK(model->data(last).toString().toStdString() == s.doc().scene().objects[7380].name);
}

TEST_CASE("studio: a property edit moves the object in the next frame, a NaN posts nothing", "[studio][panel]") {
  Studio s;
  int posted = 0;
  s.doc().setPoster([&](Edit e) {
    ++posted;
    s.window.session().post(std::move(e));
  });
  const SceneObjectId id = s.doc().scene().objects[1].id;
  s.doc().setSelection({id});
  auto* x = qobject_cast<NumberField*>(s.window.propertyPanel()->field("translation.x"));
  REQUIRE(x);
  x->setFocus();
  x->selectAll();
  QTest::keyClicks(x, "1.25");
  QTest::keyClick(x, Qt::Key_Return);
  CHECK(s.doc().scene().find(id)->transform.translation.x == 1.25f);
  REQUIRE(waitFor([&] {
    auto snapshot = s.window.session().session().snapshot();
    return snapshot.wait_for(std::chrono::seconds(5)) == std::future_status::ready &&
           snapshot.get().find(id)->transform.translation.x == 1.25f;
  }));
  // Rotation past y = 90 degrees stays as typed (Euler angles would read it back as 85).
  auto* ry = qobject_cast<NumberField*>(s.window.propertyPanel()->field("rotation.y"));
  ry->setFocus();
  ry->selectAll();
  QTest::keyClicks(ry, "95");
  QTest::keyClick(ry, Qt::Key_Return);
  CHECK(ry->text() == "95");
  QTest::keyClick(ry, Qt::Key_Up);  // steps of 5
  CHECK(ry->text() == "100");
  const glm::quat expected = fromEulerDegrees({0.0f, 100.0f, 0.0f});
  CHECK(glm::length(glm::vec4(s.doc().scene().find(id)->transform.rotation.x - expected.x,
                              s.doc().scene().find(id)->transform.rotation.y - expected.y,
                              s.doc().scene().find(id)->transform.rotation.z - expected.z,
                              s.doc().scene().find(id)->transform.rotation.w - expected.w)) < 1e-5f);
  x->setFocus();

  const Scene before = s.doc().scene();
  const int postedBefore = posted, steps = s.doc().undoStack()->count();
  for (const char* bad : {"nan", "inf", "-inf", "1e39", "2e6", "abc"}) {
    x->setFocus();
    x->selectAll();
    QTest::keyClicks(x, bad);
    QTest::keyClick(x, Qt::Key_Return);
    CHECK(posted == postedBefore);
    CHECK(s.doc().undoStack()->count() == steps);
    CHECK(x->text() == "1.25");  // the old value back in the field
  }
  CHECK(s.doc().scene() == before);
}

TEST_CASE("studio: the panel's homing rule reaches the structure, and undo brings the default back",
          "[studio][panel]") {
  Studio s;
  REQUIRE(s.doc().scene().settings.accel == AccelKind::HierarchicalGrid);
  auto* choice = qobject_cast<QComboBox*>(s.window.propertyPanel()->field("cellsPerAxis"));
  REQUIRE(choice);
  CHECK(choice->isEnabled());
  CHECK(choice->currentData().toInt() == AccelSettings{}.cellsPerAxis);
  // Choose the paper's rule as a person would: open the list, pick the first entry.
  choice->setFocus();
  QTest::keyClick(choice, Qt::Key_Home);
  CHECK(s.doc().scene().settings.accelSettings.cellsPerAxis == 2);
  s.doc().undoStack()->undo();
  CHECK(s.doc().scene().settings.accelSettings.cellsPerAxis == AccelSettings{}.cellsPerAxis);
  CHECK(choice->currentData().toInt() == AccelSettings{}.cellsPerAxis);
}

TEST_CASE("studio: opening a broken project changes nothing and names the JSON path", "[studio][files]") {
  Studio s;
  pushRename(s.doc(), s.doc().scene().objects[0].id, "unsaved");
  const Scene before = s.doc().scene();
  const int steps = s.doc().undoStack()->count();
  test::TempFile broken("hgrid_studio_broken.hgrid");
  {
    std::ofstream out(broken.path);
    out << R"({"format": "hgrid-project", "version": 1, "objects": [{"id": 0, "kind": "sphere",
              "transform": {"translation": [0, 0, "x"]}}]})";
  }
  QString error;
  CHECK_FALSE(s.window.openScene(QString::fromStdString(broken.path.string()), &error));
  CHECK(error.contains("/objects/0/transform/translation"));
  CHECK(s.doc().scene() == before);
  CHECK(s.doc().undoStack()->count() == steps);
  CHECK(s.doc().isModified());
}

TEST_CASE("studio: a mesh file imports as one instance, a broken one changes nothing", "[studio][files]") {
  HGRID_REQUIRE_DATA_DIR(data);
  Studio s;
  const Scene before = s.doc().scene();
  QString error;
  REQUIRE(s.window.importMesh(QString::fromStdString((data / "teapot.obj").string()), &error));
  REQUIRE(s.doc().scene().objects.size() == before.objects.size() + 1);
  const SceneObject& instance = s.doc().scene().objects.back();
  CHECK(instance.kind == ShapeKind::Mesh);
  CHECK(s.doc().scene().meshes.at(instance.mesh).name == "teapot.obj");
  CHECK(s.doc().selection() == ObjectIds{instance.id});
  CHECK(s.window.outliner()
            ->model()
            ->data(s.window.outliner()->model()->indexOf(instance.id, OutlinerModel::KindColumn))
            .toString() == "mesh: teapot.obj");
  // The session renders it: its picture equals a from-scratch render.
  const auto frame = test::waitForConvergedFrame(s.window);
  REQUIRE(frame);
  CHECK(
      test::compareImages(frame->image, test::renderFromScratch(s.doc().scene(), s.doc().sessionRenderOptions()), 1e-3f)
          .fractionOver < 1e-3);
  s.doc().undoStack()->undo();
  CHECK(s.doc().scene() == before);

  test::TempFile broken("hgrid_studio_broken.obj");
  {
    std::ofstream out(broken.path);
    out << "v 0 0 0\nv 1 0 0\nf 1 2 7\n";
  }
  const int steps = s.doc().undoStack()->count();
  CHECK_FALSE(s.window.importMesh(QString::fromStdString(broken.path.string()), &error));
  CHECK(error.contains("hgrid_studio_broken.obj"));
  CHECK(s.doc().scene() == before);
  CHECK(s.doc().undoStack()->count() == steps);
}

TEST_CASE("studio: recent files, newest first, ten at most, a missing one greyed", "[studio][files]") {
  QSettings().remove("files/recent");
  test::TempFile project("hgrid_studio_recent.hgrid");
  {
    SceneDocument doc(makeBuiltinScene("sphereflake:1"));
    doc.saveAs(QString::fromStdString(project.path.string()));
  }
  for (int i = 0; i < 12; ++i) settings::addRecentFile(QString("/nonexistent/scene%1.hgrid").arg(i));
  Studio s;
  REQUIRE(s.window.openScene(QString::fromStdString(project.path.string())));
  const QStringList recent = settings::recentFiles();
  REQUIRE(recent.size() == settings::kRecentFileCount);
  CHECK(recent.front() == QString::fromStdString(project.path.string()));
  CHECK(recent[1] == "/nonexistent/scene11.hgrid");
  CHECK_FALSE(recent.contains("/nonexistent/scene2.hgrid"));  // the oldest went
  settings::addRecentFile(recent[3]);  // again: moves to the front, once
  CHECK(settings::recentFiles().front() == recent[3]);
  CHECK(settings::recentFiles().count(recent[3]) == 1);
  auto* menu = s.window.findChild<QMenu*>("recentMenu");
  REQUIRE(menu);
  Q_EMIT menu->aboutToShow();
  int enabled = 0, greyed = 0;
  for (QAction* a : menu->actions()) (a->isEnabled() ? enabled : greyed) += 1;
  CHECK(enabled == 1);  // the project; the rest do not exist
  CHECK(greyed == settings::kRecentFileCount - 1);
}

TEST_CASE("studio: the dock layout comes back, and the history dock shows the undo stack", "[studio][files]") {
  {
    Studio s;
    auto* history = s.window.findChild<QUndoView*>();
    REQUIRE(history);
    CHECK(history->stack() == s.doc().undoStack());
    s.window.addDockWidget(Qt::RightDockWidgetArea, s.window.outliner());  // moved by the user
    REQUIRE(s.window.close());
  }
  Studio again;
  CHECK(again.window.dockWidgetArea(again.window.outliner()) == Qt::RightDockWidgetArea);
  again.window.addDockWidget(Qt::LeftDockWidgetArea, again.window.outliner());
  REQUIRE(again.window.close());
}

TEST_CASE("studio: closing with unsaved changes asks, and Cancel keeps the window", "[studio][files]") {
  Studio s;
  pushRename(s.doc(), s.doc().scene().objects[0].id, "unsaved");
  CHECK(s.window.isWindowModified());
  bool asked = false;
  QTimer::singleShot(100, [&] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box) return;
    asked = true;
    box->button(QMessageBox::Cancel)->click();
  });
  CHECK_FALSE(s.window.close());
  CHECK(asked);
  CHECK(s.window.isVisible());
  QTimer::singleShot(100, [&] {
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget()))
      box->button(QMessageBox::Discard)->click();
  });
  CHECK(s.window.close());
}

}  // namespace hgrid::studio
