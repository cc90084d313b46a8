// mcvDirectionTable.h -- the paper's pre-computed random directions (sec. 4), built once from the
// shared model (mcvDirectionTableEntry) so the GPU's 3D texture and the reference's lookups hold
// the same MCV_DIRECTION_TABLE_SIZE unit vectors. Internal; not wrapped.
#ifndef mcvDirectionTable_h
#define mcvDirectionTable_h

#include "MCVolumeRenderingCoreModule.h"

#include <glm/glm.hpp>

#include <vector>

namespace mcv
{
// Entry i is mcvDirectionTableEntry(i); built on first use (thread-safe), about 3 MB.
MCVOLUMERENDERINGCORE_EXPORT const std::vector<glm::vec3>& DirectionTable();
} // namespace mcv

#endif
