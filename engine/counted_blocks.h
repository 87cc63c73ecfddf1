#pragma once
// Counted blocks: many short lists of 32-bit words in one array, each list
// one block of `block` words (a power of two): word 0 is the count, words
// 1..count the items. NeighbourLists (a disk's partners) and CellGrid (a
// cell's disks) both store their lists this way, so reading a list is one
// contiguous run, and both double every block when one fills.
//
//   CountedWords w(2 * 4, 0);           // two blocks of 4 words
//   std::uint32_t block = 4;
//   double_blocks(w, block);            // block == 8, counts and items kept
#include <cstdint>
#include <vector>

#include "engine/aligned_allocator.h"

namespace hopperflow::engine {

using CountedWords = std::vector<std::uint32_t, AlignedAllocator<std::uint32_t>>;

// Doubles the block size, keeping every block's count and items in order (rare: a list outgrew its block).
inline void double_blocks(CountedWords& words, std::uint32_t& block) {
  const std::uint32_t old = block;
  const std::size_t blocks = words.size() / old;
  block *= 2;
  CountedWords w(blocks * block, 0);
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::uint32_t k = 0; k <= words[b * old]; ++k) w[b * block + k] = words[b * old + k];
  words.swap(w);
}

}  // namespace hopperflow::engine
