#include "render/animation_clock.h"

namespace hgrid {

void AnimationClock::setPlaying(bool playing) {
  if (playing == m_playing) return;
  if (playing)
    m_playStart = SessionClock::now();
  else
    m_animationTime = m_shownTime;  // what is shown: playing again goes on from there
  m_playing = playing;
}

void AnimationClock::reset() {
  m_playing = false;
  m_animationTime = m_shownTime = 0.0f;
}

float AnimationClock::now() const {
  return m_animationTime + float(millisecondsBetween(m_playStart, SessionClock::now()) / 1000.0);
}

}  // namespace hgrid
