#include "mcvDirectionTable.h"

#include "mcvShading.h"

namespace mcv
{
const std::vector<glm::vec3>& DirectionTable()
{
  static const std::vector<glm::vec3> table = []
  {
    std::vector<glm::vec3> t(static_cast<size_t>(MCV_DIRECTION_TABLE_SIZE));
    for (uint i = 0; i < MCV_DIRECTION_TABLE_SIZE; ++i)
    {
      t[i] = mcvDirectionTableEntry(i);
    }
    return t;
  }();
  return table;
}
} // namespace mcv
