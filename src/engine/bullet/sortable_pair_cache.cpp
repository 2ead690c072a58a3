#include "engine/bullet/sortable_pair_cache.h"

#include <algorithm>

namespace millsim {

void SortablePairCache::sort_pairs() {
  btBroadphasePairArray& pairs = getOverlappingPairArray();
  const int n = pairs.size();
  keys_.resize(size_t(n));
  for (int i = 0; i < n; ++i)
    keys_[size_t(i)] = {(std::uint64_t(pairs[i].m_pProxy0->getUid()) << 32) | std::uint32_t(pairs[i].m_pProxy1->getUid()), i};
  if (std::is_sorted(keys_.begin(), keys_.end())) return;
  std::sort(keys_.begin(), keys_.end());  // a pair of ids occurs once: no ties
  copy_.resize(size_t(n));
  for (int i = 0; i < n; ++i) copy_[size_t(i)] = pairs[keys_[size_t(i)].second];
  for (int i = 0; i < n; ++i) pairs[i] = copy_[size_t(i)];
  // Rebuild the hash chains as btHashedOverlappingPairCache::growTables does (table size = the pair
  // array's capacity, a power of two; the same hash of the two ids).
  const unsigned mask = unsigned(pairs.capacity() - 1);
  for (int i = 0; i < m_hashTable.size(); ++i) m_hashTable[i] = BT_NULL_PAIR;
  for (int i = 0; i < m_next.size(); ++i) m_next[i] = BT_NULL_PAIR;
  for (int i = 0; i < n; ++i) {
    const unsigned h = hash(unsigned(pairs[i].m_pProxy0->getUid()), unsigned(pairs[i].m_pProxy1->getUid())) & mask;
    m_next[i] = m_hashTable[int(h)];
    m_hashTable[int(h)] = i;
  }
}

unsigned SortablePairCache::hash(unsigned id1, unsigned id2) {
  unsigned key = id1 | (id2 << 16);
  key += ~(key << 15);
  key ^= (key >> 10);
  key += (key << 3);
  key ^= (key >> 6);
  key += ~(key << 11);
  key ^= (key >> 16);
  return key;
}

}  // namespace millsim
