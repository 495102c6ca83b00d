// A tiny per-ray memory of the objects already intersected, so an object
// referenced from several cells (or, wrapped, from one physical cell seen as
// several logical ones) is tested once per ray. Every test uses the ray's
// whole interval (tMin, best t), so a skipped retest can never find a closer
// hit: the mailbox only saves work. It lives on the stack: no allocation per
// ray, and queries stay const and thread-safe.
#pragma once

#include <cstdint>

#include "geometry/hit.h"

namespace hgrid {

class RayMailbox {
 public:
  static constexpr int kSize = 8;

  // True when id was tested recently; otherwise remembers it and says false.
  bool testedBefore(ObjectId id) {
    for (ObjectId seen : m_ids)
      if (seen == id) return true;
    m_ids[m_next] = id;
    m_next = (m_next + 1) % kSize;
    return false;
  }

 private:
  ObjectId m_ids[kSize] = {kInvalidObject, kInvalidObject, kInvalidObject, kInvalidObject,
                           kInvalidObject, kInvalidObject, kInvalidObject, kInvalidObject};
  int m_next = 0;
};

}  // namespace hgrid
