#include "mcvMPI.h"

#include "vtkMultiProcessController.h"

#include <algorithm>
#include <cstdlib>

#ifdef MCV_HAVE_MPI
#include "vtkMPI.h"
#include "vtkMPIController.h"
#endif

namespace mcvcli
{
namespace
{
// The number of processes an MPI launcher (Open MPI, MPICH's Hydra, PMIx) started; 0 without one.
int LaunchedProcesses()
{
  for (const char* name : { "OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE" })
  {
    if (const char* value = std::getenv(name))
    {
      return std::max(1, std::atoi(value));
    }
  }
  return std::getenv("PMIX_RANK") ? 1 : 0;
}
} // namespace

MPISession::MPISession(int* argc, char*** argv)
{
  const int launched = LaunchedProcesses();
#ifdef MCV_HAVE_MPI
  if (launched > 0)
  {
    auto controller = vtkSmartPointer<vtkMPIController>::New();
    controller->Initialize(argc, argv);
    vtkMultiProcessController::SetGlobalController(controller);
    this->Controller = controller;
    // The launch's processes; how each render splits its work is the settings' choice.
    this->Processes = mcv::RenderPartition::Of(controller, nullptr);
  }
#else
  (void)argc;
  (void)argv;
  if (launched > 1)
  {
    this->Why = "started for " + std::to_string(launched) +
      " processes, but this build has no MPI (configure with MPI found for mpirun)";
  }
#endif
}

MPISession::~MPISession()
{
  if (this->Controller)
  {
    this->Controller->Finalize();
    vtkMultiProcessController::SetGlobalController(nullptr);
  }
}

void MPISession::Abort(int code)
{
#ifdef MCV_HAVE_MPI
  if (this->Controller)
  {
    MPI_Abort(MPI_COMM_WORLD, code);
  }
#endif
  std::exit(code);
}
} // namespace mcvcli
