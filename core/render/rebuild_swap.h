// A RenderSession's background rebuild as its worker drives it
// (render_session.h): started on the world's geometry when the world says one
// is due (the logical box stretched past the threshold, or dead ids
// outnumbering the live ones: session_world.h), fed the world's geometry
// changes through the change log while it builds (background_rebuild.h), and
// swapped into the world between two passes once built. A rebuild that fails
// is not started again until the scene changes. The worker's own; the
// rebuild's thread touches only its copy.
#pragma once

#include <functional>

#include "render/background_rebuild.h"
#include "render/session_world.h"

namespace hgrid {

class RebuildSwap {
 public:
  explicit RebuildSwap(SessionWorld& world) : m_world(world) {}

  bool running() const { return m_rebuild.running(); }
  bool ready() const { return m_rebuild.ready(); }  // built, waiting to be swapped in

  // Starts a rebuild when one is due and none runs; `built` and `wake` as
  // BackgroundRebuild::start takes them.
  void startIfDue(const std::function<void()>& built, std::function<void()> wake);
  // Installs a rebuild that is ready() in the world (the log replayed).
  // Returns whether it was started for dead ids, not for the box. Throws
  // what the build threw; the world keeps its structure then.
  bool swapIn();
  // Drops a running rebuild (its structure is being replaced, or the world
  // made again) and stops logging into it.
  void abandon();
  // The scene changed: a rebuild that failed may be tried again.
  void sceneChanged() { m_failed = false; }

 private:
  SessionWorld& m_world;
  BackgroundRebuild m_rebuild;
  bool m_failed = false;    // no rebuild until the scene changes
  bool m_compacts = false;  // the running rebuild was started for dead ids, not for the box
};

}  // namespace hgrid
