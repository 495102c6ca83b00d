#include "base/memory_policy.h"

#include <malloc.h>

namespace hgrid {

void returnLargeBlocksToTheSystem() {
#if defined(__GLIBC__)
  // Setting it also switches off glibc's dynamic threshold (mallopt(3)).
  mallopt(M_MMAP_THRESHOLD, int(kMmapThresholdBytes));
#endif
}

}  // namespace hgrid
