#include "mcvDistributed.h"

#include "mcvShading.h"
#include "vtkMCVolumeRenderSettings.h"

#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <cmath>

namespace mcv
{
namespace
{
constexpr int kMomentsTag = 7301;
constexpr int kRowsTag = 7302;

void MergeRecords(std::vector<float>& into, const std::vector<float>& other)
{
  for (size_t i = 0; i + kMomentRecord <= into.size(); i += kMomentRecord)
  {
    RunningMoments<glm::dvec3> m = ReadMomentRecord(&into[i]);
    m.Merge(ReadMomentRecord(&other[i]));
    WriteMomentRecord(m, &into[i]);
  }
}

// A rank's layer array (its rows of it) into the whole image's array of the same name, row j to
// image row mcvImageRow(j). An array the whole has not, or of another shape, is left out.
void PlaceRows(vtkDataArray* source, const ImageRows& rows, vtkImageData* whole)
{
  const vtkIdType width = whole->GetDimensions()[0];
  vtkDataArray* target = whole->GetPointData()->GetArray(source->GetName());
  if (!target || source->GetNumberOfComponents() != target->GetNumberOfComponents() ||
    source->GetNumberOfTuples() != width * rows.Count)
  {
    return;
  }
  for (int j = 0; j < rows.Count; ++j)
  {
    target->InsertTuples(mcvImageRow(j, rows.First, rows.Stride) * width, width, j * width, source);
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

RenderPartition RenderPartition::Of(
  vtkMultiProcessController* controller, vtkMCVolumeRenderSettings* settings)
{
  RenderPartition p;
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    p.Controller = controller;
    p.Rank = controller->GetLocalProcessId();
    p.Ranks = controller->GetNumberOfProcesses();
    p.Tiles = settings && settings->GetDistributedSplit() == vtkMCVolumeRenderSettings::SPLIT_TILES;
  }
  return p;
}

unsigned RenderPartition::FirstSample(double done, int perIteration) const
{
  return mcvPartitionedFirstSample(static_cast<uint>(std::lround(done)),
    static_cast<uint>(std::max(perIteration, 1)), static_cast<uint>(this->SampleRank()),
    static_cast<uint>(this->SampleRanks()));
}

ImageRows RenderPartition::RowsOf(int height) const
{
  ImageRows rows;
  rows.Total = height;
  if (!this->SplitsTiles())
  {
    rows.Count = height;
    return rows;
  }
  rows.First = this->Rank;
  rows.Stride = this->Ranks;
  rows.Count = std::max(0, (height - this->Rank + this->Ranks - 1) / this->Ranks);
  return rows;
}

bool CheckTileRows(const RenderPartition& partition, const ImageRows& rows, std::string& why)
{
  if (!partition.SplitsTiles() || rows.Count > 0)
  {
    return true;
  }
  why = "an image of " + std::to_string(rows.Total) + " rows cannot be split by rows between " +
    std::to_string(partition.Ranks) + " processes: use fewer processes or split by samples";
  return false;
}

double GatherImageRows(
  const RenderPartition& partition, vtkImageData* rows, int totalRows, vtkImageData* whole)
{
  if (!partition.SplitsTiles())
  {
    return 0.0;
  }
  // Array by array, each as it is (no serialised copy of the layers): the count, then the arrays.
  vtkPointData* from = rows->GetPointData();
  double sent = 0.0;
  if (!partition.IsRoot())
  {
    const int arrays = from->GetNumberOfArrays();
    partition.Controller->Send(&arrays, 1, 0, kRowsTag);
    for (int a = 0; a < arrays; ++a)
    {
      vtkDataArray* array = from->GetArray(a);
      partition.Controller->Send(array, 0, kRowsTag);
      sent += static_cast<double>(array->GetNumberOfValues()) * array->GetDataTypeSize();
    }
  }
  else
  {
    const int width = rows->GetDimensions()[0];
    whole->Initialize();
    whole->SetExtent(0, width - 1, 0, totalRows - 1, 0, 0);
    whole->SetOrigin(rows->GetOrigin());
    whole->SetSpacing(rows->GetSpacing());
    for (int a = 0; a < from->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* source = from->GetArray(a);
      auto array = vtkSmartPointer<vtkDataArray>::Take(source->NewInstance());
      array->SetName(source->GetName());
      array->SetNumberOfComponents(source->GetNumberOfComponents());
      array->SetNumberOfTuples(static_cast<vtkIdType>(width) * totalRows);
      array->Fill(0.0); // defined even where a rank's array were missing (never, by the plan)
      whole->GetPointData()->AddArray(array);
      PlaceRows(source, partition.RowsOf(totalRows), whole);
    }
    if (vtkDataArray* scalars = from->GetScalars())
    {
      whole->GetPointData()->SetActiveScalars(scalars->GetName());
    }
    whole->GetFieldData()->DeepCopy(rows->GetFieldData());
    RenderPartition other = partition;
    for (other.Rank = 1; other.Rank < partition.Ranks; ++other.Rank)
    {
      int arrays = 0;
      partition.Controller->Receive(&arrays, 1, other.Rank, kRowsTag);
      for (int a = 0; a < arrays; ++a)
      {
        vtkNew<vtkFloatArray> received; // every layer is float (mcv::MakeLayerImage)
        partition.Controller->Receive(received, other.Rank, kRowsTag);
        PlaceRows(received, other.RowsOf(totalRows), whole);
      }
    }
  }
  double all = 0.0;
  for (double bytes : GatherFromEveryRank(partition, sent))
  {
    all += bytes;
  }
  return all;
}

double ReduceMomentsToRoot(const RenderPartition& partition, std::vector<float>& records)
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

std::string FirstFailure(const RenderPartition& partition, const std::string& failure)
{
  if (!partition.Distributed())
  {
    return failure;
  }
  // The lowest failing rank, and whether every rank failed.
  const int mine[2] = { failure.empty() ? partition.Ranks : partition.Rank,
    failure.empty() ? 0 : 1 };
  int lowest[2] = { partition.Ranks, 0 };
  partition.Controller->AllReduce(mine, lowest, 2, vtkCommunicator::MIN_OP);
  const int first = lowest[0];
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
  // Where every rank failed (a failure they already agreed on), naming one would say nothing.
  return lowest[1] == 1 ? message : "rank " + std::to_string(first) + ": " + message;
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

std::vector<double> GatherFromEveryRank(const RenderPartition& partition, double value)
{
  std::vector<double> values(static_cast<size_t>(partition.Ranks), value);
  if (partition.Distributed())
  {
    partition.Controller->AllGather(&value, values.data(), 1);
  }
  return values;
}

int BroadcastFromRoot(const RenderPartition& partition, int value)
{
  if (partition.Distributed())
  {
    partition.Controller->Broadcast(&value, 1, 0);
  }
  return value;
}
} // namespace mcv
