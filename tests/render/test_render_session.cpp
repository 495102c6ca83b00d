// RenderSession: the worker thread, its edit queue and its frames. The
// oracles are the scene the edits describe (applyEdit on a plain scene, the
// studio document's path), which the session's own scene must equal, and a
// from-scratch render of it, which the converged frame must equal pixel for
// pixel, whatever the interleaving of posts, passes and rebuilds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>
#include <mutex>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <future>
#include <random>
#include <stdexcept>
#include <thread>

#include "render/pinhole_camera.h"
#include "render/render_fixtures.h"
#include "render/session_test_support.h"
#include "render/render_session.h"
#include "render/session_world.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_shapes.h"

namespace hgrid {
namespace {

using namespace std::chrono_literals;
constexpr auto kWait = test::kSessionWait;

using test::idle;
using test::largestDifference;
using test::reference;
using test::smallOptions;

Scene sceneWith(AccelKind kind) {
  Scene s = test::mixedScene();
  s.settings.accel = kind;
  return s;
}

// Polls until `done` holds (a frame's contents, not its time); false after kWait.
bool waitFor(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

// Random edits of a scene, each applied to `model` (the reference) as it is
// made, so they are always valid for it. Mostly moves; far moves stretch the
// grids' logical box (and start background rebuilds).
class EditMaker {
 public:
  EditMaker(Scene& model, std::uint32_t seed, SceneObjectId firstNewId)
      : m_model(model), m_rng(seed), m_nextId(firstNewId) {}

  Edit next(bool far = true) {
    std::uniform_real_distribution<float> u(-2.5f, 2.5f);
    const auto& objects = m_model.objects;
    const SceneObjectId any = objects[m_rng() % objects.size()].id;
    SceneEdit e;
    switch (m_rng() % 10) {
      case 0:
      case 1:
      case 2: e = edit::Move{any, {u(m_rng), u(m_rng), 1.0f + 0.3f * u(m_rng)}}; break;
      case 3: e = edit::Scale{any, glm::vec3(0.3f + 0.1f * u(m_rng))}; break;
      case 4: e = edit::Rotate{any, glm::angleAxis(u(m_rng), glm::normalize(glm::vec3(1, 1, 2)))}; break;
      case 5:
        if (objects.size() > 4) {
          e = edit::Delete{any};
          m_deleted.push_back(any);
          break;
        }
        [[fallthrough]];
      case 6:
        if (!m_deleted.empty()) {  // undo of a delete: the same id back
          e = edit::Add{test::sphereObject(m_deleted.back(), {u(m_rng), u(m_rng), 0.8f}, 0.4f, 2)};
          m_deleted.pop_back();
        } else {
          e = edit::Add{test::sphereObject(m_nextId++, {u(m_rng), u(m_rng), 0.6f}, 0.3f, 1)};
        }
        break;
      case 7: e = edit::AssignMaterial{any, std::uint32_t(m_rng() % m_model.materials.size())}; break;
      case 8: {
        Camera c = m_model.camera;
        c.from.x += 0.2f * u(m_rng);
        e = edit::SetCamera{c};
        break;
      }
      case 9:
        e = edit::Move{any, {far ? 15.0f * u(m_rng) : u(m_rng), u(m_rng), 1.0f}};
        break;
    }
    REQUIRE(applyEdit(m_model, e).applied());
    return toEdit(std::move(e));
  }

 private:
  Scene& m_model;
  std::mt19937 m_rng;
  SceneObjectId m_nextId;
  std::vector<SceneObjectId> m_deleted;
};

std::vector<SceneObject> objectsById(Scene scene) {
  std::sort(scene.objects.begin(), scene.objects.end(), [](auto& a, auto& b) { return a.id < b.id; });
  return scene.objects;
}

// The whole scene, object order included.
void requireSameScene(const Scene& got, const Scene& want) {
  INFO("first difference: " << test::firstDifference(got, want));
  REQUIRE(got == want);
}

// The object seen through pixel (x, y), by brute force over a fresh geometry.
std::optional<SceneObjectId> pickByBruteForce(const Scene& scene, const RenderOptions& options, int x, int y) {
  const SceneGeometryView view = buildGeometry(scene);
  const std::unique_ptr<Accelerator> brute = makeAccelerator(AccelKind::Brute);
  brute->build(view.geometry);
  brute->commit();
  const PinholeCamera camera(scene.camera, options.width, options.height);
  Hit hit;
  if (!brute->intersect(camera.ray(float(x) + 0.5f, float(y) + 0.5f), hit)) return std::nullopt;
  return scene.objects[view.objectIndex[hit.object]].id;
}

// The same objects, whatever their order (two posting threads interleave).
void requireSameObjects(const Scene& got, const Scene& want) { CHECK(objectsById(got) == objectsById(want)); }

}  // namespace

TEST_CASE("RenderSession converges to the one-shot render of its scene", "[session]") {
  for (AccelKind kind : allAccelKinds()) {
    INFO(accelName(kind));
    const Scene scene = sceneWith(kind);
    RenderSession session(scene, smallOptions());
    const auto frame = idle(session);
    CHECK(frame->converged);
    CHECK(frame->samplesPerPixel == smallOptions().spp);
    CHECK(frame->error.empty());
    CHECK(largestDifference(frame->image, reference(scene, smallOptions())) == 0.0f);
  }
}

TEST_CASE("RenderSession: after random edits, some mid-pass, the image equals a from-scratch render",
          "[session][equivalence]") {
  for (AccelKind kind : allAccelKinds()) {
    INFO(accelName(kind));
    const Scene start = sceneWith(kind);  // one mesh asset for both: scenes compare it by pointer
    Scene model = start;
    EditMaker maker(model, 11u + std::uint32_t(kind), 100);
    // The first edits are posted by the worker itself as a pass starts, so
    // that pass is cut short: edits that surely arrive mid-pass. On every
    // other pass, as the first pass after a restart is never cut short (it
    // alternates into step after at most one miss).
    std::deque<Edit> early;
    for (int i = 0; i < 30; ++i) early.push_back(maker.next());
    std::atomic<RenderSession*> live{nullptr};
    bool postNow = false;
    SessionOptions options;
    options.beforePass = [&] {
      RenderSession* session = live.load();
      postNow = !postNow;
      for (int i = 0; i < 2 && postNow && session && !early.empty(); ++i) {
        session->post(std::move(early.front()));
        early.pop_front();
      }
    };
    RenderSession session(start, smallOptions(), options);
    live = &session;
    session.post(edit::SetMaterial{0, model.materials[0]});  // the same material: passes run from here on
    const auto deadline = SessionClock::now() + kWait;
    while (SessionClock::now() < deadline && (!session.latestFrame() || session.latestFrame()->editSeq < 31))
      std::this_thread::sleep_for(1ms);
    REQUIRE(session.latestFrame()->editSeq >= 31);  // the material and the 30 early edits
    std::mt19937 timing(5);
    for (int burst = 0; burst < 12; ++burst) {
      const int edits = 1 + int(timing() % 8);
      for (int i = 0; i < edits; ++i) session.post(maker.next());
      // Sometimes wait a little: the next burst then lands mid-pass.
      if (timing() % 2) std::this_thread::sleep_for(std::chrono::milliseconds(timing() % 4));
    }
    const auto frame = idle(session);
    CHECK(frame->error.empty());
    CHECK(frame->converged);
    CHECK(frame->stats.passesCancelled >= 10);
    requireSameScene(session.snapshot().get(), model);
    // Embree's BVH differs between a refitted and a fresh build, and with
    // it the order of its ray/triangle tests; our structures agree exactly.
    const float tolerance = kind == AccelKind::Embree ? 1e-4f : 0.0f;
    CHECK(largestDifference(frame->image, reference(model, smallOptions())) <= tolerance);
  }
}

TEST_CASE("RenderSession rebuilds in the background and replays the edits that arrive meanwhile",
          "[session][rebuild]") {
  for (AccelKind kind : {AccelKind::HierarchicalGrid, AccelKind::InteractiveGrid}) {
    INFO(accelName(kind));
    Scene model = sceneWith(kind);
    std::promise<void> built, release;
    auto releaseFuture = release.get_future().share();
    std::atomic<int> rebuildsStarted{0};
    SessionOptions options;
    options.beforeRebuildSwap = [&] {
      if (rebuildsStarted++ == 0) {
        built.set_value();
        releaseFuture.wait();
      }
    };
    RenderSession session(model, smallOptions(), options);
    idle(session);
    // Far beyond the scene: the logical box passes twice the physical one.
    const SceneObjectId moved = model.objects[3].id;
    const edit::Move far{moved, {60.0f, 0.0f, 1.0f}};
    REQUIRE(applyEdit(model, far).applied());
    session.post(far);
    REQUIRE(built.get_future().wait_for(kWait) == std::future_status::ready);
    // The second structure is built and waits; rendering and edits go on
    // with the first.
    EditMaker maker(model, 3, 200);
    for (int i = 0; i < 40; ++i) session.post(maker.next(false));
    const edit::Move back{moved, {0.0f, 1.5f, 2.0f}};
    applyEdit(model, back);  // Missing when the maker deleted the object: the session drops it too
    session.post(back);
    auto during = session.latestFrame();
    const auto deadline = SessionClock::now() + kWait;
    while (SessionClock::now() < deadline && !(during && during->stats.rebuildRunning && during->editSeq > 1)) {
      std::this_thread::sleep_for(5ms);
      during = session.latestFrame();
    }
    REQUIRE(during);
    CHECK(during->stats.rebuildRunning);  // frames were published while it waited
    CHECK(during->stats.rebuilds == 0);
    release.set_value();
    const auto frame = idle(session);
    CHECK(frame->stats.rebuilds >= 1);
    CHECK_FALSE(frame->stats.rebuildRunning);
    CHECK(frame->error.empty());
    requireSameScene(session.snapshot().get(), model);
    CHECK(largestDifference(frame->image, reference(model, smallOptions())) == 0.0f);
  }
}

TEST_CASE("RenderSession compacts the ids deleted objects leave: adds and deletes keep the geometry bounded",
          "[session][rebuild]") {
  // Geometry ids are never reused, so without compaction every add that
  // reached the structure grows its per-object tables for good (the soak
  // found this as resident memory growing with the edits).
  Scene model = sceneWith(AccelKind::HierarchicalGrid);
  const auto post = [&model](RenderSession& session, SceneEdit e) {
    REQUIRE(applyEdit(model, e).applied());
    return session.post(toEdit(std::move(e)));
  };
  // Once, while the first compacting structure is built and waits to be
  // swapped in: edits the worker applies to the live one and logs, so the
  // replay on the compacted copy must find each old id's new one.
  RenderSession* live = nullptr;
  std::atomic<bool> loggedOnce{false};
  SceneObjectId nextId = 1000;
  SessionOptions options;
  options.beforeRebuildSwap = [&] {
    if (loggedOnce.exchange(true)) return;
    std::uint64_t seq = 0;
    for (int i = 0; i < 5; ++i) seq = post(*live, edit::Add{test::sphereObject(nextId++, {0.3f * float(i), 0.5f, 1.0f}, 0.2f, 1)});
    post(*live, edit::Delete{nextId - 3});
    post(*live, edit::Move{model.objects[1].id, {0.2f, -0.4f, 1.1f}});
    seq = post(*live, edit::Move{nextId - 1, {-0.5f, 0.2f, 0.9f}});
    REQUIRE(waitFor([&] { return live->latestFrame()->editSeq >= seq; }));
  };
  RenderSession session(model, smallOptions(), options);
  live = &session;
  idle(session);
  // Rounds of adds, applied, then their deletes: each add reaches the
  // structure before its delete, so each round leaves 64 dead ids.
  constexpr int kRounds = 40, kPerRound = 64;
  for (int round = 0; round < kRounds; ++round) {
    const SceneObjectId first = nextId;
    for (int i = 0; i < kPerRound; ++i)
      post(session, edit::Add{test::sphereObject(nextId++, {0.05f * float(i % 8), 0.05f * float(i / 8), 0.7f}, 0.1f)});
    idle(session);
    for (SceneObjectId id = first; id < first + kPerRound; ++id) post(session, edit::Delete{id});
    idle(session);
  }
  // The objects that lived through the compactions still answer to their
  // ids: each moves where the model says.
  for (std::size_t i = 0; i < model.objects.size(); i += 2)
    post(session, edit::Move{model.objects[i].id, model.objects[i].transform.translation + glm::vec3(0.1f, 0.0f, 0.0f)});
  const auto frame = idle(session);
  CHECK(loggedOnce);
  CHECK(frame->stats.rebuilds >= 1);
  CHECK(frame->error.empty());
  // Dead ids never outnumber the live ones by more than the slack, where
  // 2560 would be dead without compaction.
  INFO(frame->stats.geometryIds << " geometry ids for " << frame->stats.objects << " objects");
  CHECK(frame->stats.geometryIds <= 2 * frame->stats.objects + kCompactionSlack);
  requireSameScene(session.snapshot().get(), model);
  CHECK(largestDifference(frame->image, reference(model, smallOptions())) == 0.0f);
  const RenderOptions o = smallOptions();
  for (const auto& [x, y] : {std::pair{o.width / 2, o.height / 2}, std::pair{o.width / 3, o.height / 2}})
    CHECK(session.pick(x, y).get() == pickByBruteForce(model, o, x, y));
}

TEST_CASE("RenderSession under two posting threads: 100,000 edits, none lost", "[session][stress]") {
  const Scene start = sceneWith(AccelKind::HierarchicalGrid);
  RenderOptions options = smallOptions();
  options.width = options.height = 16;
  options.spp = 1000000;  // never idle while the edits pour in
  RenderSession session(start, options);
  constexpr int kEditsPerThread = 50000;
  // Each thread edits objects of its own id range, over its own model.
  auto poster = [&](SceneObjectId firstId, std::uint32_t seed) {
    Scene model;
    model.materials = start.materials;
    std::mt19937 rng(seed);
    std::vector<SceneObjectId> live;
    SceneObjectId nextId = firstId;
    for (int i = 0; i < kEditsPerThread; ++i) {
      std::uniform_real_distribution<float> u(-3.0f, 3.0f);
      SceneEdit e;
      const unsigned roll = rng() % 10;
      if (live.size() < 5 || (roll == 0 && live.size() < 150)) {
        e = edit::Add{test::sphereObject(nextId, {u(rng), u(rng), 1.0f}, 0.1f)};
        live.push_back(nextId++);
      } else if (roll == 1) {
        const std::size_t k = rng() % live.size();
        e = edit::Delete{live[k]};
        live[k] = live.back();
        live.pop_back();
      } else if (roll == 2) {
        e = edit::Scale{live[rng() % live.size()], glm::vec3(0.05f + 0.02f * std::abs(u(rng)))};
      } else {
        e = edit::Move{live[rng() % live.size()], {u(rng), u(rng), 1.0f + 0.2f * u(rng)}};
      }
      if (!applyEdit(model, e).applied()) throw std::logic_error("the stress test made an invalid edit");
      session.post(toEdit(std::move(e)));
    }
    return model;
  };
  auto a = std::async(std::launch::async, poster, 1000, 1);
  auto b = std::async(std::launch::async, poster, 1000000, 2);
  const Scene modelA = a.get(), modelB = b.get();
  Scene expected = start;
  for (const Scene* m : {&modelA, &modelB})
    expected.objects.insert(expected.objects.end(), m->objects.begin(), m->objects.end());
  requireSameObjects(session.snapshot().get(), expected);
  session.post(edit::SetRenderOptions{smallOptions()});
  const auto frame = idle(session);
  CHECK(frame->error.empty());
  const SessionStats& s = frame->stats;
  // Every edit is accounted for: applied, merged into an earlier one, or
  // dropped; the scene edits of both threads plus the options and snapshot.
  CHECK(s.editsPosted == 2 * kEditsPerThread + 2);
  CHECK(s.editsApplied + s.editsCoalesced + s.editsDropped == 2 * kEditsPerThread);
  CHECK(s.editsDropped == 0);  // each thread edits only its own live objects
  CHECK(s.editsRejected == 0);
  CHECK(largestDifference(frame->image, reference(expected, smallOptions())) == 0.0f);
}

TEST_CASE("RenderSession picks the object at a pixel, in queue order", "[session][pick]") {
  Scene scene = sceneWith(AccelKind::HierarchicalGrid);
  scene.camera = {{0.0f, -8.0f, 1.0f}, {0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 1.0f}, 40.0f};
  const SceneObjectId mirror = scene.objects[2].id;  // the unit sphere at (0, 0, 1): the image centre
  RenderOptions options = smallOptions();
  RenderSession session(scene, options);
  CHECK(session.pick(options.width / 2, options.height / 2).get() == std::optional<SceneObjectId>(mirror));
  CHECK(session.pick(0, 0).get() == std::nullopt);  // the sky
  CHECK(session.pick(-1, 5).get() == std::nullopt);
  // A pick behind a move sees the moved scene.
  session.post(edit::Move{mirror, {30.0f, 0.0f, 30.0f}});
  const auto afterMove = session.pick(options.width / 2, options.height / 2).get();
  CHECK(afterMove != std::optional<SceneObjectId>(mirror));
  session.post(edit::Move{mirror, {0.0f, 0.0f, 1.0f}});
  CHECK(session.pick(options.width / 2, options.height / 2).get() == std::optional<SceneObjectId>(mirror));
}

TEST_CASE("RenderSession: errors are values, the worker lives on", "[session][errors]") {
  Scene model = sceneWith(AccelKind::HierarchicalGrid);
  std::atomic<bool> failNext{false};
  SessionOptions options;
  options.beforePass = [&] {
    if (failNext.exchange(false)) throw std::runtime_error("injected failure");
  };
  RenderSession session(model, smallOptions(), options);
  idle(session);
  const SceneObjectId id = model.objects[2].id;
  session.post(edit::Move{id, {NAN, 0.0f, 0.0f}});
  auto frame = idle(session);
  CHECK_THAT(frame->error, Catch::Contains("move of object " + std::to_string(id)));
  RenderOptions absurd = smallOptions();
  absurd.width = 1000000;
  session.post(edit::SetRenderOptions{absurd});
  frame = idle(session);
  CHECK_THAT(frame->error, Catch::Contains("larger than"));
  CHECK(frame->stats.editsRejected == 2);
  CHECK(frame->image.width == smallOptions().width);
  requireSameScene(session.snapshot().get(), model);  // nothing changed

  failNext = true;
  session.post(edit::SetMaterial{0, model.materials[0]});
  frame = idle(session);
  CHECK(frame->failed);
  CHECK_THAT(frame->error, Catch::Contains("injected failure"));
  // The next edit renders again, and the image is right.
  const edit::Move move{id, {0.2f, 0.0f, 1.0f}};
  REQUIRE(applyEdit(model, move).applied());
  session.post(move);
  frame = idle(session);
  CHECK_FALSE(frame->failed);
  CHECK(frame->converged);
  CHECK(largestDifference(frame->image, reference(model, smallOptions())) == 0.0f);
}

TEST_CASE("RenderSession: a camera change, new render options and a switched structure", "[session]") {
  Scene model = sceneWith(AccelKind::HierarchicalGrid);
  RenderSession session(model, smallOptions());
  idle(session);
  Camera camera = model.camera;
  camera.from = {3.0f, -5.0f, 3.0f};
  REQUIRE(applyEdit(model, edit::SetCamera{camera}).applied());
  session.post(edit::SetCamera{camera});
  auto frame = idle(session);
  CHECK(largestDifference(frame->image, reference(model, smallOptions())) == 0.0f);

  RenderOptions bigger = smallOptions();
  bigger.width = 24;
  bigger.height = 20;
  bigger.spp = 3;
  session.post(edit::SetRenderOptions{bigger});
  for (AccelKind kind : {AccelKind::Bvh, AccelKind::Grid, AccelKind::HierarchicalGrid}) {
    const edit::SwitchAccel to{kind, AccelSettings{}};
    REQUIRE(applyEdit(model, to).applied());
    session.post(to);
    frame = idle(session);
    CHECK(frame->samplesPerPixel == 3);
    CHECK(largestDifference(frame->image, reference(model, bigger)) == 0.0f);
  }
  // A scene loaded whole replaces everything.
  auto other = std::make_shared<const Scene>(sceneWith(AccelKind::InteractiveGrid));
  session.post(edit::LoadScene{other});
  frame = idle(session);
  CHECK(largestDifference(frame->image, reference(*other, bigger)) == 0.0f);
}

TEST_CASE("RenderSession plays motion paths through its queue and pauses", "[session][animation]") {
  Scene scene = sceneWith(AccelKind::HierarchicalGrid);
  const SceneObjectId bouncing = scene.objects[3].id;
  const glm::vec3 base = scene.objects[3].transform.translation;
  scene.motions.push_back(MotionPath{bouncing, base, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.5f}, 2.0f, 0.0f});
  RenderSession session(scene, smallOptions());
  idle(session);
  session.post(edit::SetPlaying{true});
  std::vector<float> heights;
  std::uint64_t seq = 0;
  const auto deadline = SessionClock::now() + kWait;
  while (SessionClock::now() < deadline && heights.size() < 5) {
    std::this_thread::sleep_for(10ms);
    const auto frame = session.latestFrame();
    if (frame->editSeq > seq) {
      seq = frame->editSeq;
      const Scene now = session.snapshot().get();
      heights.push_back(now.objects[3].transform.translation.z);
    }
  }
  REQUIRE(heights.size() >= 3);
  CHECK(std::adjacent_find(heights.begin(), heights.end(), std::not_equal_to<>()) != heights.end());  // it moves
  for (float z : heights) CHECK(std::abs(z - base.z) <= 0.5f + 1e-5f);  // along its path
  session.post(edit::SetPlaying{false});
  const auto frame = idle(session);
  CHECK(frame->converged);
  const Scene paused = session.snapshot().get();
  std::this_thread::sleep_for(30ms);
  CHECK(session.snapshot().get().objects[3].transform.translation == paused.objects[3].transform.translation);
  CHECK(largestDifference(frame->image, reference(paused, smallOptions())) == 0.0f);
}

TEST_CASE("RenderSession goes idle while playing once no animated object is left", "[session][animation]") {
  Scene scene = sceneWith(AccelKind::HierarchicalGrid);
  const SceneObjectId bouncing = scene.objects[3].id;
  scene.motions.push_back(MotionPath{bouncing, scene.objects[3].transform.translation, {}, {0.0f, 0.0f, 0.5f}, 2.0f, 0.0f});
  RenderSession session(scene, smallOptions());
  session.post(edit::SetPlaying{true});
  session.post(edit::Delete{bouncing});
  const auto frame = idle(session);  // no busy animation loop without a moving object
  CHECK(frame->converged);
}

TEST_CASE("RenderSession publishes latest-wins: a reader holding a frame does not hold the worker",
          "[session]") {
  RenderOptions options = smallOptions();
  options.spp = 64;
  const Scene scene = sceneWith(AccelKind::HierarchicalGrid);
  RenderSession session(scene, options);
  const std::shared_ptr<const Frame> held = idle(session);
  const Image copy = held->image;
  // An edit restarts the render: new frames while this one is held.
  Material red = scene.materials[1];
  red.baseColor = {1.0f, 0.0f, 0.0f};
  session.post(edit::SetMaterial{1, red});
  const auto frame = idle(session);
  CHECK(frame->number > held->number);
  CHECK(frame->samplesPerPixel == 64);
  CHECK(largestDifference(held->image, copy) == 0.0f);  // still intact
  CHECK(largestDifference(frame->image, copy) > 0.0f);
}

TEST_CASE("RenderSession shuts down cleanly mid-pass, answering pending picks", "[session]") {
  RenderOptions options = smallOptions();
  options.width = options.height = 128;
  options.spp = 1000;
  std::future<std::optional<SceneObjectId>> pending;
  {
    RenderSession session(sceneWith(AccelKind::Bvh), options);
    session.post(edit::Move{2, {0.0f, 0.0f, 1.5f}});
    pending = session.pick(64, 64);
  }
  REQUIRE(pending.wait_for(kWait) == std::future_status::ready);
  CHECK_NOTHROW(pending.get());  // answered (nothing, or what it saw), not a broken promise
}

}  // namespace hgrid

namespace hgrid {

TEST_CASE("RenderSession publishes the grid overlay with the selected object's cells", "[session][overlay]") {
  Scene scene = sceneWith(AccelKind::HierarchicalGrid);
  const SceneObjectId selected = scene.objects[3].id;
  RenderSession session(scene, smallOptions());
  CHECK(idle(session)->overlay == nullptr);  // off until asked for
  session.post(edit::SetOverlay{true, 16});
  session.post(edit::Select{selected});
  auto frame = idle(session);
  REQUIRE(frame->overlay);
  const GridOverlay& overlay = *frame->overlay;
  REQUIRE(overlay.selectedLevel >= 0);
  REQUIRE_FALSE(overlay.levels.empty());
  const auto& home = overlay.levels[std::size_t(overlay.selectedLevel)];
  REQUIRE_FALSE(home.selectedCells.empty());
  // The selected sphere (radius 0.5 at (-1.8, -0.8, 0.5)) overlaps each of its cells.
  const Aabb sphere{scene.objects[3].transform.translation - glm::vec3(0.5f),
                    scene.objects[3].transform.translation + glm::vec3(0.5f)};
  for (const Aabb& cell : home.selectedCells)
    CHECK(glm::all(glm::lessThanEqual(cell.lo, sphere.hi)) & glm::all(glm::lessThanEqual(sphere.lo, cell.hi)));
  for (const auto& level : overlay.levels) CHECK(level.occupiedCells.size() <= 16);
  // A move far away: the logical box grows past the physical one.
  session.post(edit::Move{selected, {20.0f, 0.0f, 0.5f}});
  frame = idle(session);
  REQUIRE(frame->overlay);
  CHECK(frame->stats.rebuilds + (frame->overlay->logical.extent().x > frame->overlay->physical.extent().x) >= 1);
  // Structures without cells have no overlay.
  session.post(edit::SwitchAccel{AccelKind::Bvh, AccelSettings{}});
  CHECK(idle(session)->overlay == nullptr);
}

TEST_CASE("RenderSession shows a new selection at once, not after the pass it cut short", "[session][overlay]") {
  Scene scene = sceneWith(AccelKind::HierarchicalGrid);
  RenderOptions options = smallOptions();
  options.spp = 100000;  // never converges while the test runs
  // Every frame, as published: the worker calls onFrame right after, so
  // latestFrame() there is that frame (latest-wins would lose it later).
  std::atomic<RenderSession*> live{nullptr};
  std::mutex mutex;
  std::vector<std::shared_ptr<const Frame>> frames;
  SessionOptions sessionOptions;
  sessionOptions.onFrame = [&] {
    if (RenderSession* s = live.load()) {
      std::lock_guard lock(mutex);
      frames.push_back(s->latestFrame());
    }
  };
  RenderSession session(scene, options, sessionOptions);
  live = &session;
  session.post(edit::SetOverlay{true, 16});
  // A full pass first, so that an image is there to show.
  REQUIRE(waitFor([&] {
    const auto frame = session.latestFrame();
    return frame && frame->samplesPerPixel >= 1;
  }));
  const std::uint64_t seq = session.post(edit::Select{scene.objects[3].id});
  std::shared_ptr<const Frame> shown;
  REQUIRE(waitFor([&] {
    std::lock_guard lock(mutex);
    const auto first = std::find_if(frames.begin(), frames.end(), [&](const auto& f) { return f->editSeq >= seq; });
    if (first != frames.end()) shown = *first;
    return shown != nullptr;
  }));
  live = nullptr;
  // The first frame to show it came without a pass: the image so far, with
  // the selected object's cells in its overlay.
  CHECK(shown->stats.rays == 0);
  CHECK_FALSE(shown->converged);
  REQUIRE(shown->overlay);
  CHECK(shown->overlay->selectedLevel >= 0);
}

TEST_CASE("RenderSession plays the paper's animated scenes", "[session][animation]") {
  for (const char* spec : {"sphereflake-animated:9", "sphereflake-animated:81", "triangles-animated"}) {
    INFO(spec);
    const Scene scene = makeBuiltinScene(spec);
    RenderOptions options = smallOptions();
    options.width = options.height = 24;
    options.spp = 1;
    RenderSession session(scene, options);
    idle(session);
    session.post(edit::SetPlaying{true});
    // Two animation steps: every moving object is posted twice.
    const auto deadline = SessionClock::now() + kWait;
    const auto edits = [&] {
      const auto f = session.latestFrame();
      return f->stats.editsApplied + f->stats.editsCoalesced;
    };
    while (SessionClock::now() < deadline && edits() < 2 * scene.motions.size()) std::this_thread::sleep_for(5ms);
    session.post(edit::SetPlaying{false});
    const auto frame = idle(session);
    CHECK(frame->error.empty());
    const Scene played = session.snapshot().get();
    std::size_t moved = 0;
    for (const MotionPath& motion : scene.motions) {
      const auto* before = scene.find(motion.object);
      const auto* after = played.find(motion.object);
      REQUIRE(after);
      moved += after->transform.translation != before->transform.translation;
    }
    CHECK(moved == scene.motions.size());  // every animated object moved
    CHECK(frame->stats.editsApplied + frame->stats.editsCoalesced >= scene.motions.size());
  }
}

}  // namespace hgrid

namespace hgrid {

TEST_CASE("RenderSession ends with the document's scene: random edits, refused ones included",
          "[session][equivalence][document]") {
  const AccelKind kinds[] = {AccelKind::HierarchicalGrid, AccelKind::InteractiveGrid, AccelKind::Grid, AccelKind::Bvh,
                             AccelKind::Embree};
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    const AccelKind kind = kinds[seed - 1];
    INFO("seed " << seed << ", " << accelName(kind));
    RenderOptions options = smallOptions();
    options.width = options.height = 16;
    options.spp = 1;
    Scene document = sceneWith(kind);
    RenderSession session(document, options);
    test::RandomSceneEdits edits(seed, true);
    std::mt19937 timing(seed);
    std::uint64_t applied = 0, missing = 0, refused = 0;
    for (int step = 0; step < 1000; ++step) {
      // The document's path: applyEdit on its own scene; then the same edit
      // posted, whatever the document made of it.
      for (const SceneEdit& e : edits.next(document)) {
        const EditResult result = applyEdit(document, e);
        applied += result.status == EditResult::Status::Applied;
        missing += result.status == EditResult::Status::Missing;
        refused += result.status == EditResult::Status::Refused;
        session.post(toEdit(e));
      }
      if (timing() % 50 == 0) requireSameScene(session.snapshot().get(), document);  // mid-stream
      if (timing() % 20 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(timing() % 3));
    }
    CHECK(refused > 10);
    CHECK(missing > 0);
    requireSameScene(session.snapshot().get(), document);

    // A last refusal, once the render has converged: its reason, the
    // document's own words, rides on the next frame.
    idle(session);
    const SceneEdit last = edit::Move{document.objects[0].id, {0.0f, NAN, 0.0f}};
    const EditResult lastResult = applyEdit(document, last);
    REQUIRE(lastResult.status == EditResult::Status::Refused);
    ++refused;
    session.post(toEdit(last));
    const auto frame = idle(session);
    CHECK_THAT(frame->error, Catch::Contains(lastResult.reason));
    const SessionStats& s = frame->stats;
    CHECK(s.editsRejected == refused);
    CHECK(s.editsDropped == missing);
    CHECK(s.editsApplied + s.editsCoalesced == applied);
    requireSameScene(session.snapshot().get(), document);
  }
}

}  // namespace hgrid

namespace hgrid {
namespace {

// Every frame as published (the worker calls onFrame right after, so
// latestFrame() there is that frame), from the one published after `live`
// is set.
struct FrameRecorder {
  std::atomic<RenderSession*> live{nullptr};
  std::mutex mutex;
  std::vector<std::shared_ptr<const Frame>> frames;

  SessionOptions options() {
    SessionOptions o;
    o.onFrame = [this] {
      if (RenderSession* s = live.load()) {
        std::lock_guard lock(mutex);
        frames.push_back(s->latestFrame());
      }
    };
    return o;
  }
};

}  // namespace

TEST_CASE("RenderSession keeps every frame's figures for a reader that misses frames", "[session][samples]") {
  Scene model = sceneWith(AccelKind::HierarchicalGrid);
  RenderOptions options = smallOptions();
  options.spp = 8;
  FrameRecorder recorder;
  RenderSession session(model, options, recorder.options());
  recorder.live = &session;
  EditMaker edits(model, 7, model.nextId);
  for (int i = 0; i < 60; ++i) {
    session.post(edits.next());
    if (i % 6 == 0) std::this_thread::sleep_for(2ms);  // some mid-pass, some between passes
  }
  const auto last = idle(session);
  const std::vector<FrameSample> all = session.samplesSince(0);
  REQUIRE(last->number < kFrameSamples);  // all of them are kept
  REQUIRE(all.size() == last->number);
  for (std::size_t i = 0; i < all.size(); ++i) REQUIRE(all[i].number == i + 1);  // in order, none missing
  CHECK(all.back() == sampleOf(*last));
  {
    std::lock_guard lock(recorder.mutex);
    REQUIRE(recorder.frames.size() > 10);
    for (const auto& frame : recorder.frames) {
      INFO("frame " << frame->number);
      CHECK(all[frame->number - 1] == sampleOf(*frame));
    }
  }
  // From a number on: only the newer ones.
  const std::vector<FrameSample> newer = session.samplesSince(last->number - 3);
  REQUIRE(newer.size() == 3);
  CHECK(newer.front().number == last->number - 2);
  CHECK(session.samplesSince(last->number).empty());
}

TEST_CASE("RenderSession's frame samples keep the newest when a reader falls behind", "[session][samples]") {
  RenderOptions options = smallOptions();
  options.width = options.height = 4;
  options.spp = int(kFrameSamples) + 500;  // a frame per pass: more than the ring holds
  RenderSession session(sceneWith(AccelKind::HierarchicalGrid), options);
  const auto last = idle(session);
  REQUIRE(last->number > kFrameSamples);
  const std::vector<FrameSample> kept = session.samplesSince(0);
  REQUIRE(kept.size() == kFrameSamples);
  CHECK(kept.front().number == last->number - kFrameSamples + 1);
  CHECK(kept.back() == sampleOf(*last));
  for (std::size_t i = 1; i < kept.size(); ++i) REQUIRE(kept[i].number == kept[i - 1].number + 1);
}

TEST_CASE("RenderSession frames carry the per-level counts of the live structure", "[session][samples]") {
  Scene model = sceneWith(AccelKind::HierarchicalGrid);
  // No background rebuild: the session's structure keeps its lattice, so a
  // world given the same edits one by one holds the same placements.
  model.settings.accelSettings.rebuildThreshold = 1e6f;  // the largest the scene checks allow
  // The pure grid: a brick's cells depend on when commit() rebuilt it, and
  // the session commits per batch where the oracle commits once.
  model.settings.accelSettings.bricks = false;
  SessionWorld oracle(model);
  RenderSession session(model, smallOptions());
  auto frame = idle(session);
  CHECK(frame->levels == oracle.accel().stats().levels);
  CHECK(frame->levels.size() > 1);

  EditMaker edits(model, 11, model.nextId);
  for (int i = 0; i < 40; ++i) {
    const Edit e = edits.next();
    session.post(e);
    oracle.apply(e);
  }
  oracle.flush();
  frame = idle(session);
  CHECK(frame->levels == oracle.accel().stats().levels);

  // A flat grid: its one level; a BVH: none.
  session.post(edit::SwitchAccel{AccelKind::Grid, AccelSettings{}});
  frame = idle(session);
  REQUIRE(frame->levels.size() == 1);
  const Scene now = session.snapshot().get();
  SceneGeometryView view = buildGeometry(now);
  auto grid = makeAccelerator(AccelKind::Grid, now.settings.accelSettings);
  grid->build(view.geometry);
  CHECK(frame->levels == grid->stats().levels);
  session.post(edit::SwitchAccel{AccelKind::Bvh, AccelSettings{}});
  CHECK(idle(session)->levels.empty());
}

TEST_CASE("RenderSession frames carry the animation time, pausing keeps it, a load stops playing",
          "[session][animation]") {
  Scene scene = sceneWith(AccelKind::HierarchicalGrid);
  const SceneObjectId bouncing = scene.objects[3].id;
  const glm::vec3 authored = scene.objects[3].transform.translation;
  const MotionPath path{bouncing, authored, {0.1f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.5f}, 2.0f, 0.0f};
  scene.motions.push_back(path);
  RenderSession session(scene, smallOptions());
  CHECK_FALSE(idle(session)->playing);
  CHECK(session.latestFrame()->animationTime == 0.0f);

  session.post(edit::SetPlaying{true});
  REQUIRE(waitFor([&] { return session.latestFrame()->animationTime > 0.05f; }));
  CHECK(session.latestFrame()->playing);
  session.post(edit::SetPlaying{false});
  const auto paused = idle(session);
  CHECK_FALSE(paused->playing);
  // The object is where its path puts it at the frame's time.
  const Scene played = session.snapshot().get();
  CHECK(played.find(bouncing)->transform.translation == path.positionAt(paused->animationTime));
  std::this_thread::sleep_for(30ms);
  session.post(edit::Select{bouncing});  // a frame without a pass: the time stays
  const auto later = idle(session);
  CHECK(later->number > paused->number);
  CHECK(later->animationTime == paused->animationTime);

  // Playing again goes on from the paused time.
  session.post(edit::SetPlaying{true});
  REQUIRE(waitFor([&] { return session.latestFrame()->animationTime > paused->animationTime; }));
  const std::vector<FrameSample> samples = session.samplesSince(later->number);
  for (const FrameSample& s : samples) CHECK(s.animationTime >= paused->animationTime);

  // A load stops playing: the new scene starts paused at time 0, where it was authored.
  session.post(edit::LoadScene{std::make_shared<const Scene>(scene)});
  const auto loaded = idle(session);
  CHECK_FALSE(loaded->playing);
  CHECK(loaded->animationTime == 0.0f);
  CHECK(session.snapshot().get().find(bouncing)->transform.translation == authored);
}

}  // namespace hgrid
