// The time of a RenderSession's motion paths (render_session.h): seconds
// played, running on the wall clock while playing. The worker moves the
// objects to now() after each full pass and marks that time shown(); pausing
// keeps the shown time, not the clock's, so playing again goes on from what
// the last frame showed. The worker's own: not thread-safe.
#pragma once

#include "render/frame.h"

namespace hgrid {

class AnimationClock {
 public:
  bool playing() const { return m_playing; }
  void setPlaying(bool playing);
  // Paused at time 0, as a new scene starts.
  void reset();

  // Seconds played, while playing.
  float now() const;
  // The time the objects were last moved to: what a frame shows.
  float shown() const { return m_shownTime; }
  void setShown(float time) { m_shownTime = time; }

 private:
  bool m_playing = false;
  float m_animationTime = 0.0f;  // seconds of animation played before m_playStart
  SessionClock::time_point m_playStart;
  float m_shownTime = 0.0f;
};

}  // namespace hgrid
