#include "render/rebuild_swap.h"

#include <exception>
#include <utility>

namespace hgrid {

void RebuildSwap::startIfDue(const std::function<void()>& built, std::function<void()> wake) {
  if (m_failed || m_rebuild.running()) return;
  const bool stretched = m_world.rebuildDue();
  if (!stretched && !m_world.compactionDue()) return;
  m_rebuild.start(m_world.view().geometry, m_world.scene().settings, built, std::move(wake));
  m_world.setChangeLog(&m_rebuild.log());
  m_compacts = !stretched;
}

bool RebuildSwap::swapIn() {
  m_world.setChangeLog(nullptr);
  try {
    BackgroundRebuild::Result rebuilt = m_rebuild.finish();
    m_world.swapIn(std::move(rebuilt.view), std::move(rebuilt.accel), rebuilt.newIds);
  } catch (const std::exception&) {  // the live structure goes on
    m_failed = true;
    throw;
  }
  return m_compacts;
}

void RebuildSwap::abandon() {
  m_world.setChangeLog(nullptr);
  m_rebuild.abandon();
}

}  // namespace hgrid
