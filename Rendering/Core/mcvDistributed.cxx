#include "mcvDistributed.h"

#include "mcvShading.h"

#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"

#include <algorithm>
#include <cmath>

namespace mcv
{
namespace
{
constexpr int kMomentsTag = 7301;

void MergeRecords(std::vector<float>& into, const std::vector<float>& other)
{
  for (size_t i = 0; i + kMomentRecord <= into.size(); i += kMomentRecord)
  {
    RunningMoments<glm::dvec3> m = ReadMomentRecord(&into[i]);
    m.Merge(ReadMomentRecord(&other[i]));
    WriteMomentRecord(m, &into[i]);
  }
}
} // namespace

RunningMoments<glm::dvec3> ReadMomentRecord(const float* record)
{
  RunningMoments<glm::dvec3> m;
  m.Count = record[0];
  m.Mean = glm::dvec3(record[1], record[2], record[3]);
  m.M2 = glm::dvec3(record[4], record[5], record[6]);
  return m;
}

void WriteMomentRecord(const RunningMoments<glm::dvec3>& m, float* record)
{
  const double values[kMomentRecord] = { m.Count, m.Mean.x, m.Mean.y, m.Mean.z, m.M2.x, m.M2.y,
    m.M2.z };
  for (int i = 0; i < kMomentRecord; ++i)
  {
    record[i] = static_cast<float>(values[i]);
  }
}

SamplePartition SamplePartition::Of(vtkMultiProcessController* controller)
{
  SamplePartition p;
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    p.Controller = controller;
    p.Rank = controller->GetLocalProcessId();
    p.Ranks = controller->GetNumberOfProcesses();
  }
  return p;
}

unsigned SamplePartition::FirstSample(double done, int perIteration) const
{
  return mcvPartitionedFirstSample(static_cast<uint>(std::lround(done)),
    static_cast<uint>(std::max(perIteration, 1)), static_cast<uint>(this->Rank),
    static_cast<uint>(this->Ranks));
}

double ReduceMomentsToRoot(const SamplePartition& partition, std::vector<float>& records)
{
  if (!partition.Distributed())
  {
    return 0.0;
  }
  const vtkIdType length = static_cast<vtkIdType>(records.size());
  std::vector<float> received(records.size());
  // Round k: ranks with bit k set (and no lower bit) send to rank - 2^k, which merges them.
  double sent = 0.0;
  for (int step = 1; step < partition.Ranks; step *= 2)
  {
    if (partition.Rank % (2 * step) == step)
    {
      partition.Controller->Send(records.data(), length, partition.Rank - step, kMomentsTag);
      sent = static_cast<double>(length) * sizeof(float);
      break;
    }
    if (partition.Rank % (2 * step) == 0 && partition.Rank + step < partition.Ranks)
    {
      partition.Controller->Receive(received.data(), length, partition.Rank + step, kMomentsTag);
      MergeRecords(records, received);
    }
  }
  double all = 0.0;
  for (double bytes : GatherFromEveryRank(partition, sent))
  {
    all += bytes;
  }
  return all;
}

std::string FirstFailure(const SamplePartition& partition, const std::string& failure)
{
  if (!partition.Distributed())
  {
    return failure;
  }
  const int mine = failure.empty() ? partition.Ranks : partition.Rank;
  int first = partition.Ranks;
  partition.Controller->AllReduce(&mine, &first, 1, vtkCommunicator::MIN_OP);
  if (first == partition.Ranks)
  {
    return std::string();
  }
  int length = partition.Rank == first ? static_cast<int>(failure.size()) : 0;
  partition.Controller->Broadcast(&length, 1, first);
  std::string message(static_cast<size_t>(length), '\0');
  if (partition.Rank == first)
  {
    message = failure;
  }
  if (length > 0)
  {
    partition.Controller->Broadcast(message.data(), length, first);
  }
  return "rank " + std::to_string(first) + ": " + message;
}

std::string ErrorEventMessage(const char* text)
{
  std::string message = text ? text : "";
  const size_t colon = message.rfind("): ");
  if (colon != std::string::npos)
  {
    message = message.substr(colon + 3);
  }
  while (!message.empty() && message.back() == '\n')
  {
    message.pop_back();
  }
  return message;
}

std::vector<double> GatherFromEveryRank(const SamplePartition& partition, double value)
{
  std::vector<double> values(static_cast<size_t>(partition.Ranks), value);
  if (partition.Distributed())
  {
    partition.Controller->AllGather(&value, values.data(), 1);
  }
  return values;
}

int BroadcastFromRoot(const SamplePartition& partition, int value)
{
  if (partition.Distributed())
  {
    partition.Controller->Broadcast(&value, 1, 0);
  }
  return value;
}
} // namespace mcv
