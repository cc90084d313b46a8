#include "mcvEmbreeBrickScene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace mcvref
{
namespace
{
struct Brick
{
  int Lo[3];
  int Hi[3];
};

// The per-query context: Embree's own context first (Embree passes it to the callbacks), then
// the double-precision ray and the best crossing so far.
struct QueryContext
{
  RTCIntersectContext Context;
  Ray IndexRay;
  double TNear;
  double TBest;
  Crossing Best;
  QueryContext(const Ray& ray, double tNear, double tFar)
    : IndexRay(ray)
    , TNear(tNear)
    , TBest(tFar)
  {
    rtcInitIntersectContext(&this->Context);
  }
};
} // namespace

struct EmbreeBrickScene::Internals
{
  RTCDevice Device = nullptr;
  RTCScene Scene = nullptr;
  const ReferenceVolume* Volume = nullptr;
  Isovalues Surfaces;
  std::vector<Brick> Bricks;
  long TotalBricks = 0;

  ~Internals()
  {
    if (this->Scene)
    {
      rtcReleaseScene(this->Scene);
    }
    if (this->Device)
    {
      rtcReleaseDevice(this->Device);
    }
  }

  // Brick interval of the double ray, clipped to the query's [tNear, tBest].
  bool Clip(const Brick& brick, const QueryContext& q, double& t0, double& t1) const
  {
    t0 = q.TNear;
    t1 = q.TBest;
    for (int a = 0; a < 3; ++a)
    {
      const double o = q.IndexRay.Origin[a], d = q.IndexRay.Direction[a];
      if (d == 0.0)
      {
        if (o < brick.Lo[a] || o > brick.Hi[a])
        {
          return false;
        }
        continue;
      }
      double ta = (brick.Lo[a] - o) / d, tb = (brick.Hi[a] - o) / d;
      if (ta > tb)
      {
        std::swap(ta, tb);
      }
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    return t0 < t1;
  }

  // The first crossing inside brick `primID` within the query's interval.
  bool CrossBrick(unsigned int primID, const QueryContext& q, Crossing& c) const
  {
    const Brick& brick = this->Bricks[primID];
    double t0, t1;
    return this->Clip(brick, q, t0, t1) &&
      this->Volume->FirstCrossingInCells(q.IndexRay, t0, t1, brick.Lo, brick.Hi, this->Surfaces, c);
  }

  static void Bounds(const RTCBoundsFunctionArguments* args)
  {
    const auto* self = static_cast<const Internals*>(args->geometryUserPtr);
    const Brick& b = self->Bricks[args->primID];
    const float pad = 1e-3f;
    args->bounds_o->lower_x = b.Lo[0] - pad;
    args->bounds_o->lower_y = b.Lo[1] - pad;
    args->bounds_o->lower_z = b.Lo[2] - pad;
    args->bounds_o->upper_x = b.Hi[0] + pad;
    args->bounds_o->upper_y = b.Hi[1] + pad;
    args->bounds_o->upper_z = b.Hi[2] + pad;
  }

  static void Intersect(const RTCIntersectFunctionNArguments* args)
  {
    if (!args->valid[0])
    {
      return;
    }
    const auto* self = static_cast<const Internals*>(args->geometryUserPtr);
    auto* q = reinterpret_cast<QueryContext*>(args->context);
    Crossing c;
    if (!self->CrossBrick(args->primID, *q, c) || !(c.T < q->TBest))
    {
      return;
    }
    q->TBest = c.T;
    q->Best = c;
    auto* rayhit = reinterpret_cast<RTCRayHit*>(args->rayhit);
    // Round up so that Embree never culls a brick that could still hold a nearer crossing.
    rayhit->ray.tfar = std::nextafter(static_cast<float>(c.T), std::numeric_limits<float>::max());
    rayhit->hit.geomID = args->geomID;
    rayhit->hit.primID = args->primID;
    rayhit->hit.u = 0.0f;
    rayhit->hit.v = 0.0f;
    rayhit->hit.Ng_x = rayhit->hit.Ng_y = 0.0f;
    rayhit->hit.Ng_z = 1.0f;
  }

  static void Occluded(const RTCOccludedFunctionNArguments* args)
  {
    if (!args->valid[0])
    {
      return;
    }
    const auto* self = static_cast<const Internals*>(args->geometryUserPtr);
    auto* q = reinterpret_cast<QueryContext*>(args->context);
    Crossing c;
    if (self->CrossBrick(args->primID, *q, c))
    {
      q->Best = c;
      reinterpret_cast<RTCRay*>(args->ray)->tfar = -std::numeric_limits<float>::infinity();
    }
  }
};

EmbreeBrickScene::EmbreeBrickScene()
  : Impl(new Internals)
{
}

EmbreeBrickScene::~EmbreeBrickScene() = default;

bool EmbreeBrickScene::Build(
  const ReferenceVolume& volume, const Isovalues& isovalues, std::string& why)
{
  Internals& s = *this->Impl;
  if (!s.Device)
  {
    // Embree's default configuration: with its TBB backend a "threads=N" setting becomes a
    // process-wide tbb::global_control that would cap the render's own arena at N threads too.
    s.Device = rtcNewDevice(nullptr);
    if (!s.Device)
    {
      why = "Embree could not create a device (error " +
        std::to_string(rtcGetDeviceError(nullptr)) + ")";
      return false;
    }
  }
  if (s.Scene)
  {
    rtcReleaseScene(s.Scene);
    s.Scene = nullptr;
  }
  s.Volume = &volume;
  s.Surfaces = isovalues;
  s.Bricks.clear();
  const int* dims = volume.Dimensions();
  int bricks[3];
  std::vector<float> ranges;
  volume.BrickRanges(kBrickCells, bricks, ranges);
  s.TotalBricks = static_cast<long>(bricks[0]) * bricks[1] * bricks[2];
  size_t n = 0;
  for (int bz = 0; bz < bricks[2]; ++bz)
  {
    for (int by = 0; by < bricks[1]; ++by)
    {
      for (int bx = 0; bx < bricks[0]; ++bx, n += 2)
      {
        bool active = false;
        for (int k = 0; k < isovalues.Count; ++k)
        {
          active |= ranges[n] < isovalues.Values[k] && ranges[n + 1] >= isovalues.Values[k];
        }
        if (!active)
        {
          continue;
        }
        Brick b;
        const int index[3] = { bx, by, bz };
        for (int a = 0; a < 3; ++a)
        {
          b.Lo[a] = index[a] * kBrickCells;
          b.Hi[a] = std::min(b.Lo[a] + kBrickCells, dims[a] - 1);
        }
        s.Bricks.push_back(b);
      }
    }
  }
  s.Scene = rtcNewScene(s.Device);
  rtcSetSceneFlags(s.Scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(s.Scene, RTC_BUILD_QUALITY_HIGH);
  if (!s.Bricks.empty())
  {
    RTCGeometry geometry = rtcNewGeometry(s.Device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned int>(s.Bricks.size()));
    rtcSetGeometryUserData(geometry, &s);
    rtcSetGeometryBoundsFunction(geometry, &Internals::Bounds, &s);
    rtcSetGeometryIntersectFunction(geometry, &Internals::Intersect);
    rtcSetGeometryOccludedFunction(geometry, &Internals::Occluded);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(s.Scene, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(s.Scene);
  const RTCError error = rtcGetDeviceError(s.Device);
  if (error != RTC_ERROR_NONE)
  {
    why = "Embree failed to build the brick scene (error " + std::to_string(error) + ")";
    return false;
  }
  return true;
}

namespace
{
void FillRay(RTCRay& ray, const Ray& r, double tNear, double tFar)
{
  ray.org_x = static_cast<float>(r.Origin.x);
  ray.org_y = static_cast<float>(r.Origin.y);
  ray.org_z = static_cast<float>(r.Origin.z);
  ray.dir_x = static_cast<float>(r.Direction.x);
  ray.dir_y = static_cast<float>(r.Direction.y);
  ray.dir_z = static_cast<float>(r.Direction.z);
  // Widen the float interval by a hair; the callbacks clip exactly in double.
  ray.tnear = std::max(0.0f, static_cast<float>(tNear) * (1.0f - 1e-6f));
  ray.tfar = std::isinf(tFar) ? std::numeric_limits<float>::infinity()
                              : static_cast<float>(tFar) * (1.0f + 1e-6f) + 1e-6f;
  ray.time = 0.0f;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
}
} // namespace

bool EmbreeBrickScene::Intersect(
  const Ray& ray, double tNear, double tFar, Crossing& crossing) const
{
  if (this->Impl->Bricks.empty())
  {
    return false;
  }
  QueryContext q(ray, tNear, tFar);
  RTCRayHit rayhit;
  FillRay(rayhit.ray, ray, tNear, tFar);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(this->Impl->Scene, &q.Context, &rayhit);
  if (q.Best.Surface < 0)
  {
    return false;
  }
  crossing = q.Best;
  return true;
}

bool EmbreeBrickScene::Occluded(const Ray& ray, double tNear, double tFar) const
{
  if (this->Impl->Bricks.empty())
  {
    return false;
  }
  QueryContext q(ray, tNear, tFar);
  RTCRay r;
  FillRay(r, ray, tNear, tFar);
  rtcOccluded1(this->Impl->Scene, &q.Context, &r);
  return q.Best.Surface >= 0;
}

long EmbreeBrickScene::GetBrickCount() const
{
  return this->Impl->TotalBricks;
}

long EmbreeBrickScene::GetActiveBrickCount() const
{
  return static_cast<long>(this->Impl->Bricks.size());
}

} // namespace mcvref
