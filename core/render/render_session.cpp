#include "render/render_session.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <iterator>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include <tbb/task_arena.h>

#include "base/check.h"
#include "base/float_environment.h"
#include "render/animation_clock.h"
#include "render/frame_board.h"
#include "render/pinhole_camera.h"
#include "render/rebuild_swap.h"
#include "render/session_world.h"
#include "scene/scene_checks.h"

namespace hgrid {

namespace {

struct Posted {
  std::uint64_t seq = 0;
  SessionClock::time_point postedAt;
  Edit edit;
};

bool isRequest(const Edit& edit) {
  return std::holds_alternative<edit::Pick>(edit) || std::holds_alternative<edit::Snapshot>(edit);
}

}  // namespace

struct RenderSession::Worker {
  Worker(Scene scene, RenderOptions render, SessionOptions options);
  ~Worker();

  std::uint64_t post(Edit edit);
  const FrameBoard& frames() const { return m_frames; }
  std::shared_ptr<const Frame> waitUntilIdle(std::chrono::milliseconds timeout);

 private:
  // The worker thread.
  void run();
  bool hasWork() const;  // something to do without a new edit
  // What a batch did that the renderer and the overlay must follow.
  struct BatchEffects {
    bool cameraChanged = false;
    bool structureReplaced = false;  // a load or a switch
    bool overlayChanged = false;     // selection or overlay settings
  };
  void applyBatch(std::vector<Posted>& batch);
  void applyOne(Edit& edit, BatchEffects& effects);
  void applyWorldEdit(const Edit& edit, BatchEffects& effects);  // a scene edit or a load
  void answerQuickPicks();
  std::optional<SceneObjectId> pickAt(const edit::Pick& pick) const;
  void swapInRebuild();
  bool animationStepDue() const;  // playing, a frame shown, and a moving object there
  bool postAnimationStep();       // false when no moving object is there
  void recoverFrom(const std::exception& error);
  bool sceneChangedSince(std::uint64_t editsBefore) const {
    return m_stats.editsApplied + m_stats.editsCoalesced != editsBefore;
  }
  void renderPass();
  void remakeRenderer();
  void refreshOverlay();
  // A frame of the renderer's image, or (failed) of the last good one.
  void publish(const PassResult& pass, double traceMs, bool failed = false);
  void publishIfConverged();
  void publishUnchangedImage();
  void wake();

  // Shared with the posting threads, under m_mutex.
  mutable std::mutex m_mutex;
  std::condition_variable m_wake;  // the worker: edits, a finished rebuild, stop
  std::condition_variable m_idle;  // waitUntilIdle
  std::deque<Posted> m_queue;
  std::vector<edit::Pick> m_quickPicks;  // posted with no edit queued before them
  std::uint64_t m_lastSeq = 0;
  bool m_isIdle = false;
  bool m_stop = false;
  bool m_batchTaken = false;  // the worker holds a batch it has not applied yet
  std::atomic<bool> m_cancel{false};           // the pass in progress stops at its next tile
  std::atomic<bool> m_stopping{false};         // the same for the first pass: only at shutdown
  std::atomic<bool> m_quickPickWaiting{false};  // m_quickPicks is not empty

  FrameBoard m_frames;  // read by latestFrame() and samplesSince() under its own lock

  // The worker's own.
  SessionOptions m_options;
  RenderOptions m_render;
  SessionWorld m_world;
  std::unique_ptr<ProgressiveRenderer> m_renderer;
  bool m_failed = false;  // the last pass threw; wait for an edit
  AnimationClock m_clock;
  bool m_overlayEnabled = false;
  std::size_t m_overlayCap = 4096;
  std::optional<SceneObjectId> m_selected;
  std::shared_ptr<const GridOverlay> m_overlay;

  SessionStats m_stats;
  std::uint64_t m_appliedSeq = 0;  // the newest edit applied

  tbb::task_arena m_arena;
  RebuildSwap m_rebuild{m_world};  // after what its wake-up uses, so it is joined first
  std::thread m_thread;            // last: starts when everything else is ready
};

RenderSession::Worker::Worker(Scene scene, RenderOptions render, SessionOptions options)
    : m_options(std::move(options)), m_render(render), m_world(std::move(scene)),
      m_arena(m_options.threads > 0 ? m_options.threads : tbb::task_arena::automatic) {
  checkRenderOptions(m_render);
  remakeRenderer();
  m_thread = std::thread([this] { run(); });
}

RenderSession::Worker::~Worker() {
  {
    std::lock_guard lock(m_mutex);
    m_stop = true;
    m_cancel = true;
    m_stopping = true;
  }
  m_wake.notify_all();
  m_thread.join();
  m_rebuild.abandon();
  // Picks nobody will answer now see nothing; snapshot futures break.
  for (edit::Pick& pick : m_quickPicks)
    if (pick.done) pick.done(std::nullopt);
  for (Posted& p : m_queue)
    if (auto* pick = std::get_if<edit::Pick>(&p.edit); pick && pick->done) pick->done(std::nullopt);
}

std::uint64_t RenderSession::Worker::post(Edit edit) {
  std::lock_guard lock(m_mutex);
  const std::uint64_t seq = ++m_lastSeq;
  // A pick with nothing before it, not even a batch the worker has taken
  // and not yet applied, is answered between two tiles.
  if (std::holds_alternative<edit::Pick>(edit) && m_queue.empty() && !m_batchTaken) {
    m_quickPicks.push_back(std::get<edit::Pick>(std::move(edit)));
    m_quickPickWaiting.store(true, std::memory_order_release);
  } else {
    if (!isRequest(edit)) m_cancel.store(true, std::memory_order_relaxed);
    m_queue.push_back(Posted{seq, SessionClock::now(), std::move(edit)});
  }
  m_isIdle = false;
  m_wake.notify_one();
  return seq;
}

std::shared_ptr<const Frame> RenderSession::Worker::waitUntilIdle(std::chrono::milliseconds timeout) {
  std::unique_lock lock(m_mutex);
  if (!m_idle.wait_for(lock, timeout, [&] { return m_isIdle && m_queue.empty() && m_quickPicks.empty(); }))
    return nullptr;
  lock.unlock();
  return m_frames.latest();
}

void RenderSession::Worker::wake() {
  { std::lock_guard lock(m_mutex); }  // a worker about to wait sees ready() first
  m_wake.notify_one();
}

void RenderSession::Worker::run() {
  const IeeeFloatScope ieee;  // base/float_environment.h
  for (;;) {
    std::vector<Posted> batch;
    {
      std::unique_lock lock(m_mutex);
      while (!m_stop && m_queue.empty() && m_quickPicks.empty() && !hasWork()) {
        m_isIdle = !m_rebuild.running();  // a running rebuild wakes the worker when built
        if (m_isIdle) {
          // Every edit posted has been taken and counted once.
          const SessionStats& n = m_stats;
          HGRID_DCHECK(m_lastSeq == n.editsApplied + n.editsCoalesced + n.editsDropped + n.editsRejected + n.editsCommands,
                       m_lastSeq << " edits posted, " << n.editsApplied << " applied, " << n.editsCoalesced
                                 << " coalesced, " << n.editsDropped << " dropped, " << n.editsRejected
                                 << " rejected, " << n.editsCommands << " commands");
          m_idle.notify_all();
        }
        m_wake.wait(lock);
      }
      if (m_stop) return;
      batch.assign(std::make_move_iterator(m_queue.begin()), std::make_move_iterator(m_queue.end()));
      m_queue.clear();
      m_batchTaken = !batch.empty();
      m_cancel.store(false, std::memory_order_relaxed);
    }
    try {
      answerQuickPicks();  // posted before anything in the batch
      if (!batch.empty()) applyBatch(batch);
      {
        std::lock_guard lock(m_mutex);
        m_batchTaken = false;
      }
      swapInRebuild();
      m_rebuild.startIfDue(m_options.beforeRebuildSwap, [this] { wake(); });
      if (animationStepDue() && postAnimationStep()) continue;  // drained and applied like any edit
      renderPass();
    } catch (const std::exception& error) {
      recoverFrom(error);
    }
  }
}

void RenderSession::Worker::recoverFrom(const std::exception& error) {
  // Out of memory, a thread that would not start: the world may be half
  // way through a flush, so it is made again from the scene, and the
  // failure is published as a value.
  {
    std::lock_guard lock(m_mutex);
    m_batchTaken = false;
  }
  m_frames.addError("session", error.what());
  try {
    m_rebuild.abandon();
    m_world.rebuild();  // all or nothing: the old structure stays if it throws
    m_renderer->rebind(m_world.view(), m_world.accel());  // allocates nothing
    m_renderer->restart();
  } catch (const std::exception& again) {
    m_frames.addError("making the structure again", again.what());
  }
  m_failed = true;
  publish(PassResult{PassResult::Kind::Cancelled, 1, m_renderer->samplesPerPixel()}, 0.0, true);
}

bool RenderSession::Worker::hasWork() const {
  return (!m_failed && !m_renderer->finished()) || m_rebuild.ready() || animationStepDue();
}

void RenderSession::Worker::applyBatch(std::vector<Posted>& batch) {
  const auto start = SessionClock::now();
  const RenderOptions optionsBefore = m_render;
  const bool playingBefore = m_clock.playing();
  const auto sceneBefore = m_stats.editsApplied + m_stats.editsCoalesced;
  BatchEffects effects;
  for (Posted& p : batch) {
    try {
      applyOne(p.edit, effects);
    } catch (const std::exception& error) {
      ++m_stats.editsRejected;
      m_frames.addError(editName(p.edit), error.what());
    }
  }
  m_world.flush();
  m_stats.updateMs = millisecondsBetween(start, SessionClock::now());

  m_frames.editsApplied(batch.front().postedAt, batch.back().postedAt);
  m_appliedSeq = batch.back().seq;
  if (!std::all_of(batch.begin(), batch.end(), [](const Posted& p) { return isRequest(p.edit); }))
    m_failed = false;  // an edit: try again
  if (sceneChangedSince(sceneBefore)) m_rebuild.sceneChanged();

  const bool sceneChanged = sceneChangedSince(sceneBefore);
  if (effects.structureReplaced || m_render != optionsBefore || m_clock.playing() != playingBefore) {
    try {
      remakeRenderer();
    } catch (const std::exception& error) {  // no memory for the new film: the old options stay
      m_frames.addError("render options", error.what());
      m_render = optionsBefore;
      remakeRenderer();
    }
  }
  else if (effects.cameraChanged)
    m_renderer->setCamera(m_world.scene().camera);  // restarts, the structure untouched
  else if (sceneChanged)
    m_renderer->restart();
  if (effects.overlayChanged || sceneChanged || effects.structureReplaced) refreshOverlay();
  const bool restarted = effects.structureReplaced || m_render != optionsBefore || m_clock.playing() != playingBefore ||
                         effects.cameraChanged || sceneChanged;
  if (!restarted) publishUnchangedImage();  // a selection is shown now, not after the pass it cut short
}

void RenderSession::Worker::applyOne(Edit& edit, BatchEffects& effects) {
  bool command = true;  // counted here; a scene edit counts itself, a refused one is counted rejected
  std::visit(Overloaded{
                 [&](edit::Pick& e) {
                   m_world.flush();  // a barrier: the pick sees every edit before it
                   if (e.done) e.done(pickAt(e));
                 },
                 [&](edit::Snapshot& e) {
                   m_world.flush();
                   if (e.done) e.done(m_world.scene());
                 },
                 [&](edit::SetRenderOptions& e) {
                   checkRenderOptions(e.options);
                   m_render = e.options;
                 },
                 [&](edit::SetPlaying& e) { m_clock.setPlaying(e.playing); },
                 [&](edit::Select& e) {
                   m_selected = e.id;
                   effects.overlayChanged = true;
                 },
                 [&](edit::SetOverlay& e) {
                   m_overlayEnabled = e.enabled;
                   m_overlayCap = e.cellCapPerLevel;
                   effects.overlayChanged = true;
                 },
                 [&](auto&) {  // a scene edit or a load
                   command = false;
                   applyWorldEdit(edit, effects);
                 },
             },
             edit);
  if (command) ++m_stats.editsCommands;
}

void RenderSession::Worker::applyWorldEdit(const Edit& edit, BatchEffects& effects) {
  const bool loads = std::holds_alternative<edit::LoadScene>(edit);
  const bool replaces = loads || std::holds_alternative<edit::SwitchAccel>(edit);
  if (replaces) m_rebuild.abandon();  // a rebuild of the structure being replaced is of no use
  switch (m_world.apply(edit)) {
    case EditOutcome::Applied: ++m_stats.editsApplied; break;
    case EditOutcome::Coalesced: ++m_stats.editsCoalesced; break;
    case EditOutcome::Dropped: ++m_stats.editsDropped; break;
    case EditOutcome::Ignored: ++m_stats.editsCommands; break;
  }
  if (std::holds_alternative<edit::SetCamera>(edit)) effects.cameraChanged = true;
  if (replaces) effects.structureReplaced = true;
  if (loads) m_clock.reset();  // a new scene starts paused at time 0
}

void RenderSession::Worker::remakeRenderer() {
  RenderOptions options = m_render;
  options.previews = m_render.previews && !m_clock.playing();  // animation frames come at full resolution
  m_renderer = std::make_unique<ProgressiveRenderer>(m_world.scene(), m_world.view(), m_world.accel(), options);
}

void RenderSession::Worker::answerQuickPicks() {
  if (!m_quickPickWaiting.exchange(false, std::memory_order_acquire)) return;
  std::vector<edit::Pick> picks;
  {
    std::lock_guard lock(m_mutex);
    picks.swap(m_quickPicks);
  }
  m_stats.editsCommands += picks.size();
  for (edit::Pick& pick : picks)
    if (pick.done) pick.done(pickAt(pick));
}

std::optional<SceneObjectId> RenderSession::Worker::pickAt(const edit::Pick& pick) const {
  const int width = pick.width > 0 ? pick.width : m_render.width;
  const int height = pick.height > 0 ? pick.height : m_render.height;
  if (pick.x < 0 || pick.y < 0 || pick.x >= width || pick.y >= height) return std::nullopt;
  const Camera& view = pick.camera ? *pick.camera : m_world.scene().camera;
  try {
    checkCamera(view);
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // a camera no ray can come from sees nothing
  }
  const PinholeCamera camera(view, width, height);
  Hit hit;
  if (!m_world.accel().intersect(camera.ray(float(pick.x) + 0.5f, float(pick.y) + 0.5f), hit)) return std::nullopt;
  return m_world.sceneObjectOf(hit.object);
}

void RenderSession::Worker::swapInRebuild() {
  if (!m_rebuild.ready()) return;
  bool compacted = false;
  try {
    compacted = m_rebuild.swapIn();
  } catch (const std::exception& error) {  // the live structure goes on; no retry until the next edit
    m_frames.addError("background rebuild", error.what());
    publishIfConverged();
    return;
  }
  m_renderer->rebind(m_world.view(), m_world.accel());
  ++m_stats.rebuilds;
  if (compacted) ++m_stats.compactions;
  refreshOverlay();
  publishIfConverged();
}

void RenderSession::Worker::publishUnchangedImage() {
  // Nothing restarted (a selection, the overlay settings, a request): the
  // image so far with the news, at once. Before the first frame there is no
  // image to show yet; the coming pass brings it.
  if (m_renderer->finished()) return publishIfConverged();
  if (const std::shared_ptr<const Frame> last = m_frames.latest(); last && !last->failed)
    publish(PassResult{PassResult::Kind::Preview, last->blockSize, m_renderer->samplesPerPixel()}, 0.0);
}

void RenderSession::Worker::publishIfConverged() {
  // No pass will run to carry the news: a frame with the same image now.
  if (m_renderer->finished()) publish(PassResult{PassResult::Kind::Finished, 1, m_renderer->samplesPerPixel()}, 0.0);
}

bool RenderSession::Worker::animationStepDue() const {
  if (!m_clock.playing() || m_renderer->samplesPerPixel() < 1) return false;
  const auto& motions = m_world.scene().motions;
  return std::any_of(motions.begin(), motions.end(),
                     [&](const MotionPath& m) { return m_world.geometryIdOf(m.object).has_value(); });
}

bool RenderSession::Worker::postAnimationStep() {
  const float t = m_clock.now();
  std::vector<Edit> moves;
  for (const MotionPath& motion : m_world.scene().motions)
    if (m_world.geometryIdOf(motion.object)) moves.push_back(edit::Move{motion.object, motion.positionAt(t)});
  if (moves.empty()) return false;
  // Queued as one, behind what was posted before; but a load or a pause
  // posted meanwhile decides what plays, and these moves are of the state
  // before it (of another scene, after a load): then they are not posted.
  std::lock_guard lock(m_mutex);
  const bool superseded = std::any_of(m_queue.begin(), m_queue.end(), [](const Posted& p) {
    return std::holds_alternative<edit::LoadScene>(p.edit) || std::holds_alternative<edit::SetPlaying>(p.edit);
  });
  if (superseded) return true;  // the queue has work either way
  const auto now = SessionClock::now();
  for (Edit& move : moves) m_queue.push_back(Posted{++m_lastSeq, now, std::move(move)});
  m_clock.setShown(t);
  return true;
}

void RenderSession::Worker::renderPass() {
  if (m_failed || m_renderer->finished()) return;
  const auto start = SessionClock::now();
  PassResult pass;
  try {
    if (m_options.beforePass) m_options.beforePass();
    m_arena.execute([&] {
      // The first pass after a restart always finishes: cancelled by every
      // edit of a drag, no frame would ever show one.
      const std::atomic<bool>* cancel = m_renderer->atFirstPass() ? &m_stopping : &m_cancel;
      pass = m_renderer->renderPass(cancel, [this](std::size_t, std::size_t) {
        // Between two tiles: answer the picks nothing is queued before.
        if (m_quickPickWaiting.load(std::memory_order_relaxed)) answerQuickPicks();
      });
    });
  } catch (const std::exception& error) {
    m_failed = true;
    m_frames.addError("render pass", error.what());
    publish(PassResult{PassResult::Kind::Cancelled, 1, m_renderer->samplesPerPixel()}, 0.0, true);
    return;
  }
  if (pass.kind == PassResult::Kind::Cancelled) {  // a new edit is waiting
    ++m_stats.passesCancelled;
    return;
  }
  publish(pass, millisecondsBetween(start, SessionClock::now()));
}

void RenderSession::Worker::refreshOverlay() {
  if (!m_overlayEnabled) {
    m_overlay.reset();
    return;
  }
  const std::optional<GeometryId> selected = m_selected ? m_world.geometryIdOf(*m_selected) : std::nullopt;
  std::optional<GridOverlay> overlay = m_world.accel().overlay(m_overlayCap, selected);
  m_overlay = overlay ? std::make_shared<const GridOverlay>(std::move(*overlay)) : nullptr;
}

void RenderSession::Worker::publish(const PassResult& pass, double traceMs, bool failed) {
  const std::shared_ptr<Frame> frame = m_frames.next();
  frame->failed = failed;
  if (failed) {
    if (const std::shared_ptr<const Frame> last = m_frames.latest()) {  // the last good image, not a half-traced one
      frame->image = last->image;
      frame->camera = last->camera;
    }
  } else {
    m_renderer->imageInto(frame->image);
    frame->camera = m_world.scene().camera;
  }
  frame->samplesPerPixel = m_renderer->samplesPerPixel();
  frame->blockSize = pass.blockSize;
  frame->converged = m_renderer->finished();
  frame->editSeq = m_appliedSeq;
  frame->overlay = m_overlay;
  frame->playing = m_clock.playing();
  frame->animationTime = m_clock.shown();
  frame->levels = m_world.accel().levelStats();

  SessionStats& stats = frame->stats;
  stats = m_stats;
  stats.traceMs = traceMs;
  stats.rays = pass.rays;
  stats.mraysPerSecond = traceMs > 0.0 ? double(pass.rays) / (traceMs * 1e3) : 0.0;
  stats.rebuildRunning = m_rebuild.running();
  stats.logicalOverPhysicalDiagonal = m_world.accel().logicalOverPhysicalDiagonal();
  stats.objects = m_world.scene().objects.size();
  stats.geometryIds = m_world.view().geometry.idCapacity();
  {
    std::lock_guard lock(m_mutex);
    stats.editsPosted = m_lastSeq;
  }
  m_frames.publish(frame);  // with the errors and the edit latencies since the last frame
  if (!m_options.onFrame) return;
  try {
    m_options.onFrame();
  } catch (const std::exception& error) {  // the consumer's fault: told in the next frame
    m_frames.addError("onFrame", error.what());
  }
}

RenderSession::RenderSession(Scene scene, RenderOptions render, SessionOptions options)
    : m_worker(std::make_unique<Worker>(std::move(scene), render, std::move(options))) {}

RenderSession::~RenderSession() = default;

std::uint64_t RenderSession::post(Edit edit) { return m_worker->post(std::move(edit)); }

std::future<std::optional<SceneObjectId>> RenderSession::pick(int x, int y) {
  auto promise = std::make_shared<std::promise<std::optional<SceneObjectId>>>();
  auto future = promise->get_future();
  post(edit::Pick{x, y, [promise](std::optional<SceneObjectId> id) { promise->set_value(id); }});
  return future;
}

std::future<Scene> RenderSession::snapshot() {
  auto promise = std::make_shared<std::promise<Scene>>();
  auto future = promise->get_future();
  post(edit::Snapshot{[promise](Scene scene) { promise->set_value(std::move(scene)); }});
  return future;
}

std::shared_ptr<const Frame> RenderSession::latestFrame() const { return m_worker->frames().latest(); }

std::vector<FrameSample> RenderSession::samplesSince(std::uint64_t afterNumber) const {
  return m_worker->frames().samplesSince(afterNumber);
}

std::shared_ptr<const Frame> RenderSession::waitUntilIdle(std::chrono::milliseconds timeout) {
  return m_worker->waitUntilIdle(timeout);
}

}  // namespace hgrid
