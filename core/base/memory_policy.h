// How the programs ask glibc's malloc to give memory back. The structures
// swing in size as a scene is edited: a grid built while an object is far
// out holds up to 2^21 cells (about 12 MB), and is freed at the next
// rebuild. glibc raises its mmap threshold to the size of each mmapped block
// freed (up to 32 MB), so after the first such grid every later one came
// from the heap, and the freed pages stayed resident: the million-edit soak
// (hgrid bench soak) grew 96 % in VmRSS while the bytes in use grew 3.6 %.
// A fixed threshold of 1 MiB keeps every large block mmapped, so freeing it
// returns it to the system (the soak's growth: 1 %). Costs: a large block's
// pages are faulted in afresh on each allocation, a few hundred microseconds
// for a frame's image.
#pragma once

#include <cstddef>

namespace hgrid {

inline constexpr std::size_t kMmapThresholdBytes = std::size_t(1) << 20;

// Called once at the start of main() by hgrid and hgrid-studio.
void returnLargeBlocksToTheSystem();

}  // namespace hgrid
