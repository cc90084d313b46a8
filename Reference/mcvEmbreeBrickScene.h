// mcvEmbreeBrickScene.h -- the one file that talks to Embree (DESIGN 2.4). The volume's cells
// are grouped into bricks of 8^3; a brick whose value range can contain an isovalue becomes a
// user-geometry primitive, and Embree's BVH over them decides which bricks a ray visits. Inside a
// brick the intersect callback runs the exact cell-wise root finder of ReferenceVolume in double
// precision (Embree's float ray only culls).
#ifndef mcvEmbreeBrickScene_h
#define mcvEmbreeBrickScene_h

#include "mcvReferenceVolume.h"

#include <memory>
#include <string>

namespace mcvref
{

class EmbreeBrickScene
{
public:
  static constexpr int kBrickCells = mcv::kBrickCells;

  EmbreeBrickScene();
  ~EmbreeBrickScene();
  EmbreeBrickScene(const EmbreeBrickScene&) = delete;
  EmbreeBrickScene& operator=(const EmbreeBrickScene&) = delete;

  // (Re)builds the bricks and the BVH for the volume and isovalues.
  bool Build(const ReferenceVolume& volume, const Isovalues& isovalues, std::string& why);

  // Nearest crossing in [tNear, tFar]; thread-safe.
  bool Intersect(const Ray& ray, double tNear, double tFar, Crossing& crossing) const;
  // Whether any crossing lies in [tNear, tFar]; thread-safe.
  bool Occluded(const Ray& ray, double tNear, double tFar) const;

  long GetBrickCount() const;
  long GetActiveBrickCount() const;

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;
};

} // namespace mcvref

#endif
