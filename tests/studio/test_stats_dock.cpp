// The Statistics dock and the animation controls in the real window: the
// charts against the figures of the frames the window received (recorded
// here from the session host's signal) and against structures built afresh
// from the document's scene; play, pause and rewind against the frames'
// animation time, their images and the document, which keeps the authored
// positions. The redraw limit is counted against the timer's ticks, never
// timed. The hidden "[.measure]" case reports the chart cost and the
// viewport's frame rate with the dock shown and hidden.
#include <catch2/catch.hpp>

#include <QAction>
#include <QBarSet>
#include <QElapsedTimer>
#include <QLabel>
#include <QLineSeries>
#include <QTest>

#include <algorithm>
#include <vector>

#include "animation_controls.h"
#include "document_commands.h"
#include "main_window.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_shapes.h"
#include "session_host.h"
#include "stats_dock.h"
#include "studio_test_support.h"
#include "viewport_widget.h"

namespace hgrid::studio {
namespace {

using test::waitFor;

// A window with the Statistics dock shown, and every frame it receives.
struct StatsStudio {
  explicit StatsStudio(Scene scene, int spp = 2) : window(std::move(scene), {}) {
    RenderOptions options = window.document().renderOptions();
    options.spp = spp;
    options.trace.maxDepth = 2;
    window.document().setRenderOptions(options);
    window.document().undoStack()->clear();
    window.resize(1200, 800);
    window.show();
    dock()->show();
    REQUIRE(QTest::qWaitForWindowExposed(&window));
    QObject::connect(&window.session(), &SessionHost::frameReady, &window,
                     [this](const std::shared_ptr<const Frame>& frame) { received.push_back(frame); });
    REQUIRE(waitFor([&] {
      const auto& f = window.viewport()->frame();
      const QSize want = window.viewport()->wantedRenderSize();
      return f && f->image.width == want.width() && f->image.height == want.height();
    }));
  }
  SceneDocument& doc() { return window.document(); }
  StatsDock* dock() { return window.statsDock(); }
  QAction* play() { return window.action("playAnimation"); }
  // Idle, shown, and every figure up to that frame taken and drawn by the dock.
  std::shared_ptr<const Frame> settle() {
    const auto frame = test::waitForConvergedFrame(window);
    REQUIRE(frame);
    dock()->tick();
    REQUIRE(dock()->history().lastNumber() == frame->number);
    return frame;
  }

  MainWindow window;
  std::vector<std::shared_ptr<const Frame>> received;
};

// Whether the frame is still in the history's window (30 s behind the newest;
// a slow build, the address one, can take longer than that).
bool inWindow(const StatsHistory& history, const Frame& frame) {
  return !history.empty() && frame.number >= history.samples().front().number;
}

bool contains(const QLineSeries* series, QPointF point) {
  const QList<QPointF> points = series->points();
  return std::find(points.begin(), points.end(), point) != points.end();
}

// Moves an object by `offset` as one undo step (what a drag in the viewport pushes).
void moveBy(SceneDocument& doc, SceneObjectId id, glm::vec3 offset) {
  Transform t = doc.object(id)->transform;
  t.translation += offset;
  pushTransforms(doc, {{id, t}}, newInteraction());
}

}  // namespace

TEST_CASE("studio: the stats dock charts the figures of every frame the window received", "[studio][stats]") {
  StatsStudio s(makeBuiltinScene("sphereflake:2"), 4);
  const SceneObjectId moved = s.doc().scene().objects[5].id;
  for (int i = 0; i < 6; ++i) {
    moveBy(s.doc(), moved, {0.05f, 0.0f, 0.0f});
    QTest::qWait(30);
  }
  const auto last = s.settle();
  REQUIRE(s.received.size() > 5);

  const StatsHistory& history = s.dock()->history();
  int latencies = 0;
  for (const auto& frame : s.received) {
    if (!inWindow(history, *frame)) continue;
    INFO("frame " << frame->number);
    const double t = history.secondsOf(frame->publishedAt);
    const FrameSample sample = sampleOf(*frame);
    for (const StatsQuantity q : {StatsQuantity::Mrays, StatsQuantity::SamplesPerPixel, StatsQuantity::EditLatency,
                                  StatsQuantity::UpdateTime, StatsQuantity::DiagonalRatio}) {
      INFO("quantity " << int(q));
      CHECK(contains(s.dock()->series(q), QPointF(t, StatsHistory::valueOf(q, sample))) ==
            StatsHistory::hasPoint(q, sample));
    }
    CHECK(contains(s.dock()->series(StatsQuantity::Mrays), QPointF(t, frame->stats.mraysPerSecond)) ==
          (frame->stats.rays > 0));
    CHECK(contains(s.dock()->series(StatsQuantity::EditLatency), QPointF(t, frame->stats.editLatencyMs)) ==
          (frame->stats.editLatencyMs > 0.0));
    latencies += frame->stats.editLatencyMs > 0.0;
  }
  CHECK(latencies >= 1);
  // None skipped: every frame the session published is a point, whether the window saw it or not.
  const std::vector<FrameSample> published = s.window.session().session().samplesSince(0);
  REQUIRE(published.size() == last->number);
  REQUIRE(published.size() < std::size_t(StatsDock::kMaxPointsPerSeries));  // no thinning here
  CHECK(s.dock()->series(StatsQuantity::SamplesPerPixel)->count() == qsizetype(published.size()));
  const auto traced = std::count_if(published.begin(), published.end(), [](const FrameSample& p) {
    return p.stats.rays > 0;
  });
  CHECK(s.dock()->series(StatsQuantity::Mrays)->count() == traced);
  CHECK(s.received.size() <= published.size());
}

TEST_CASE("studio: the per-level bars are the levels of the structure built afresh from the document's scene",
          "[studio][stats]") {
  StatsStudio s(makeBuiltinScene("sphereflake:3"));
  const auto expectLevels = [&](AccelKind kind) {
    const SceneGeometryView view = buildGeometry(s.doc().scene());
    auto fresh = makeAccelerator(kind, s.doc().scene().settings.accelSettings);
    fresh->build(view.geometry);
    fresh->commit();
    const std::vector<LevelStats> levels = fresh->stats().levels;
    REQUIRE(s.dock()->shownLevels() == levels);
    QBarSet* occupied = s.dock()->occupiedCellsSet();
    QBarSet* objects = s.dock()->objectsSet();
    REQUIRE(occupied->count() == qsizetype(levels.size()));
    REQUIRE(objects->count() == qsizetype(levels.size()));
    for (std::size_t l = 0; l < levels.size(); ++l) {
      CHECK(occupied->at(qsizetype(l)) == std::max(double(levels[l].occupiedCells), StatsDock::kLogAxisFloor));
      CHECK(objects->at(qsizetype(l)) == std::max(double(levels[l].objects), StatsDock::kLogAxisFloor));
    }
    return levels;
  };
  s.settle();
  const auto hgrid = expectLevels(AccelKind::HierarchicalGrid);
  CHECK(hgrid.size() > 2);
  CHECK(s.dock()->levelsTitle().startsWith("hgrid"));

  const auto switchTo = [&](AccelKind kind) {
    SceneSettings settings = s.doc().scene().settings;
    settings.accel = kind;
    pushSettings(s.doc(), settings);
    REQUIRE(waitFor([&] {
      const auto& f = s.window.viewport()->frame();
      return f && f->levels.size() == (kind == AccelKind::Bvh ? 0u : kind == AccelKind::HierarchicalGrid ? 2u : 1u);
    }));
    s.settle();
  };
  switchTo(AccelKind::InteractiveGrid);
  CHECK(expectLevels(AccelKind::InteractiveGrid).size() == 1);
  CHECK(s.dock()->levelsTitle() == "igrid: one level");
  switchTo(AccelKind::Bvh);
  CHECK(s.dock()->shownLevels().empty());
  CHECK(s.dock()->occupiedCellsSet()->count() == 0);
  CHECK(s.dock()->levelsTitle() == "bvh: not a grid, no levels");
}

TEST_CASE("studio: the diagonal ratio follows the frames, the threshold the scene, rebuilds are marked",
          "[studio][stats]") {
  StatsStudio s(makeBuiltinScene("sphereflake:2"));
  s.settle();
  SceneSettings settings = s.doc().scene().settings;
  settings.accelSettings.rebuildThreshold = 3.0f;
  pushSettings(s.doc(), settings);
  s.settle();
  // A sphere far out stretches the logical box past the threshold: a background rebuild.
  const SceneObjectId far = s.doc().scene().objects[3].id;
  moveBy(s.doc(), far, {0.5f, 0.0f, 0.0f});
  moveBy(s.doc(), far, {400.0f, 0.0f, 0.0f});  // far past the floor, the scene's widest object
  REQUIRE(waitFor([&] {
    const auto& f = s.window.viewport()->frame();
    return f && f->stats.rebuilds >= 1 && !f->stats.rebuildRunning;
  }));
  const auto last = s.settle();

  const StatsHistory& history = s.dock()->history();
  const QLineSeries* ratio = s.dock()->series(StatsQuantity::DiagonalRatio);
  for (const auto& frame : s.received)
    if (inWindow(history, *frame))
      CHECK(contains(ratio, {history.secondsOf(frame->publishedAt), frame->stats.logicalOverPhysicalDiagonal}));
  CHECK(ratio->points().back().y() == double(last->stats.logicalOverPhysicalDiagonal));
  // Frames traced before the rebuild swapped in show the stretch (the window may have missed them).
  const bool stretched = std::any_of(history.samples().begin(), history.samples().end(),
                                     [](const FrameSample& f) { return f.stats.logicalOverPhysicalDiagonal > 3.0f; });
  CHECK(stretched);
  const QList<QPointF> threshold = s.dock()->thresholdSeries()->points();
  REQUIRE(threshold.size() == 2);
  CHECK(threshold[0].y() == double(s.doc().scene().settings.accelSettings.rebuildThreshold));
  CHECK(threshold[1].y() == 3.0);

  // The rebuild's marker lies between the last frame received before it and the first after.
  REQUIRE(s.dock()->rebuildMarkers().size() == last->stats.rebuilds);
  const double marker = s.dock()->rebuildMarkers().front();
  for (const auto& frame : s.received) {
    const double t = history.secondsOf(frame->publishedAt);
    if (frame->stats.rebuilds == 0) CHECK(t < marker);
    if (frame->stats.rebuilds >= 1) CHECK(t >= marker);
  }
}

TEST_CASE("studio: the stats dock redraws at most once a tick, only when new figures came, not while hidden",
          "[studio][stats]") {
  StatsStudio s(makeBuiltinScene("sphereflake:2"));
  StatsDock* dock = s.dock();
  dock->setFloating(true);  // showing and hiding it leaves the viewport's size, so no new frames
  s.settle();
  const int redraws = dock->redraws(), ticks = dock->ticks();
  REQUIRE(waitFor([&] { return dock->ticks() >= ticks + 5; }));
  CHECK(dock->redraws() == redraws);  // nothing new: nothing drawn

  // A stream of edits: a redraw per tick at most.
  const SceneObjectId moved = s.doc().scene().objects[5].id;
  const int streamTicks = dock->ticks(), streamRedraws = dock->redraws();
  for (int i = 0; i < 40; ++i) {
    moveBy(s.doc(), moved, {0.01f, 0.0f, 0.0f});
    QTest::qWait(10);
  }
  s.settle();
  CHECK(dock->redraws() > streamRedraws);
  CHECK(dock->redraws() - streamRedraws <= dock->ticks() - streamTicks + 1);  // + the settle's own tick

  // Hidden: the figures are still taken (none is lost), nothing is drawn.
  dock->hide();
  const int hiddenRedraws = dock->redraws();
  moveBy(s.doc(), moved, {0.1f, 0.0f, 0.0f});
  const auto frame = s.settle();
  CHECK(dock->history().lastNumber() == frame->number);
  CHECK(dock->redraws() == hiddenRedraws);
  dock->show();
  const int shownTicks = dock->ticks();
  REQUIRE(waitFor([&] { return dock->ticks() > shownTicks; }));
  CHECK(dock->redraws() == hiddenRedraws + 1);  // what came meanwhile, drawn once
}

TEST_CASE("studio: play advances the animation and changes the image, pause keeps the time, the document stays",
          "[studio][animation]") {
  StatsStudio s(makeBuiltinScene("sphereflake-animated"), 1);
  const Scene authored = s.doc().scene();
  const auto before = s.settle();
  QAction* play = s.play();
  REQUIRE(play->isEnabled());
  CHECK_FALSE(play->isChecked());
  CHECK(before->animationTime == 0.0f);

  // Space in the viewport plays.
  s.window.viewport()->setFocus();
  QTest::keyClick(s.window.viewport(), Qt::Key_Space);
  CHECK(play->isChecked());
  REQUIRE(waitFor([&] {
    const auto& f = s.window.viewport()->frame();
    return f->playing && f->animationTime > 0.0f && f->number > before->number + 1;
  }));
  const auto playing = s.window.viewport()->frame();
  CHECK(test::compareImages(playing->image, before->image, 1e-3f).fractionOver > 0.01);  // the spheres moved
  auto* label = s.window.findChild<QLabel*>("animationTime");
  REQUIRE(label);

  QTest::keyClick(s.window.viewport(), Qt::Key_Space);
  CHECK_FALSE(play->isChecked());
  const auto paused = s.settle();
  CHECK_FALSE(paused->playing);
  CHECK(paused->animationTime > 0.0f);
  CHECK(label->text() == QString("t = %1 s").arg(double(paused->animationTime), 0, 'f', 2));
  // Later frames (a camera move) keep the time.
  Camera camera = s.doc().scene().camera;
  camera.from.x += 0.1f;
  s.doc().setCamera(camera);
  const auto later = s.settle();
  CHECK(later->number > paused->number);
  CHECK(later->animationTime == paused->animationTime);
  CHECK_FALSE(later->playing);

  // The document kept the authored positions: playing is the session's view.
  for (const SceneObject& o : authored.objects) REQUIRE(s.doc().object(o.id)->transform == o.transform);
  CHECK_FALSE(s.doc().isModified());
  CHECK(s.doc().undoStack()->count() == 0);

  // Rewind: the authored positions, time 0.
  s.window.action("rewindAnimation")->trigger();
  REQUIRE(waitFor([&] { return s.window.viewport()->frame()->animationTime == 0.0f; }));
  const auto rewound = s.settle();
  const Scene session = s.window.session().session().snapshot().get();
  for (const SceneObject& o : authored.objects) REQUIRE(session.find(o.id)->transform == o.transform);
  CHECK(rewound->animationTime == 0.0f);
}

TEST_CASE("studio: play is off without motion paths, and opening another scene stops it", "[studio][animation]") {
  StatsStudio s(makeBuiltinScene("sphereflake:2"));
  CHECK_FALSE(s.play()->isEnabled());
  CHECK_FALSE(s.window.action("rewindAnimation")->isEnabled());

  REQUIRE(s.window.openScene("builtin:triangles-animated"));
  REQUIRE(s.play()->isEnabled());
  s.play()->trigger();
  REQUIRE(waitFor([&] { return s.window.viewport()->frame()->playing; }));
  REQUIRE(s.window.openScene("builtin:sphereflake-animated:9"));
  CHECK_FALSE(s.play()->isChecked());
  CHECK(s.play()->isEnabled());
  const auto frame = s.settle();  // idle: nothing plays
  CHECK_FALSE(frame->playing);
  CHECK(frame->animationTime == 0.0f);
  REQUIRE(s.window.openScene("builtin:sphereflake:1"));
  CHECK_FALSE(s.play()->isEnabled());
}

TEST_CASE("studio: chart cost and the viewport's frame rate with the stats dock shown and hidden",
          "[.measure][studio][stats]") {
  // Playing an animated scene, and a drag (a move of a sphere every 16 ms,
  // as the viewport posts them) on the sphereflake.
  struct Case {
    const char* scene;
    bool drag;
  };
  for (const Case c : {Case{"triangles-animated", false}, Case{"sphereflake-animated", false},
                       Case{"sphereflake", true}}) {
    StatsStudio s(makeBuiltinScene(c.scene), c.drag ? 16 : 1);
    s.dock()->setFloating(true);  // the viewport keeps its size either way
    s.dock()->resize(1200, 260);
    s.settle();
    const SceneObjectId dragged = s.doc().scene().objects[1].id;
    const auto run = [&](bool shown) {
      s.dock()->setVisible(shown);
      const int redraws = s.dock()->redraws();
      const std::size_t updates = s.dock()->updateCosts().values().size();
      std::vector<std::size_t> paints;
      for (ChartView* v : s.dock()->chartViews()) paints.push_back(v->paintCosts().values().size());
      const std::size_t framesBefore = s.received.size();
      const std::uint64_t publishedBefore = s.window.viewport()->frame()->number;
      QElapsedTimer clock;
      clock.start();
      if (c.drag) {
        const std::uint64_t interaction = newInteraction();
        for (int step = 0; clock.elapsed() < 8000; ++step) {
          Transform t = s.doc().object(dragged)->transform;
          t.translation.x += step % 100 < 50 ? 0.002f : -0.002f;
          pushTransforms(s.doc(), {{dragged, t}}, interaction);
          QTest::qWait(16);
        }
      } else {
        s.play()->setChecked(true);
        QTest::qWait(8000);
        s.play()->setChecked(false);
      }
      const double seconds = double(clock.elapsed()) / 1000.0;
      const double fps = double(s.received.size() - framesBefore) / seconds;
      const double published = double(s.window.viewport()->frame()->number - publishedBefore) / seconds;
      // The costs logged during the run (fewer than CostLog::kKept: none dropped).
      CostLog update, paint;
      const auto& u = s.dock()->updateCosts().values();
      for (std::size_t i = updates; i < u.size(); ++i) update.add(u[i]);
      for (std::size_t v = 0; v < paints.size(); ++v) {
        const auto& p = s.dock()->chartViews()[v]->paintCosts().values();
        for (std::size_t i = paints[v]; i < p.size(); ++i) paint.add(p[i]);
      }
      WARN(c.scene << (c.drag ? " drag" : " playing") << ", dock " << (shown ? "shown" : "hidden")
                   << ": viewport shows " << fps << " frames/s (session publishes " << published << ") over "
                   << seconds << " s; " << s.dock()->redraws() - redraws << " redraws; series update median "
                   << update.median() << " ms, max " << update.max() << " ms; chart paints "
                   << paint.values().size() << ", median " << paint.median() << " ms, max " << paint.max()
                   << " ms");
      s.settle();
    };
    run(true);
    run(false);
  }
}

}  // namespace hgrid::studio
