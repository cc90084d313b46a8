// mcvMPI.h -- mcvolume-render under an MPI launcher (mpirun -np N mcvolume-render ...): MPI is
// started only when a launcher started the process (its environment says so), so a plain run
// never touches MPI; every rank then renders a share of the samples (mcvDistributed.h), only the
// root (rank 0) prints and writes, and a fatal error on any rank stops them all.
#ifndef mcvMPI_h
#define mcvMPI_h

#include "mcvDistributed.h"

#include "vtkSmartPointer.h"

#include <string>

class vtkMultiProcessController;

namespace mcvcli
{
class MPISession
{
public:
  // Starts MPI when launched by mpirun/mpiexec and built with MPI; otherwise one process. Fails
  // (Failure()) when launched for several processes by a build without MPI, where each would
  // render everything and write the same files.
  MPISession(int* argc, char*** argv);
  ~MPISession();
  MPISession(const MPISession&) = delete;
  MPISession& operator=(const MPISession&) = delete;

  // The processes of the launch (one process without a launcher).
  const mcv::RenderPartition& Partition() const { return this->Processes; }
  // Whether an MPI launcher started this process (the report then records the ranks).
  bool Launched() const { return this->Controller != nullptr; }
  const std::string& Failure() const { return this->Why; }
  // Stops every rank at once (a fatal exception on one of them), with `code`.
  [[noreturn]] void Abort(int code);

private:
  vtkSmartPointer<vtkMultiProcessController> Controller;
  mcv::RenderPartition Processes;
  std::string Why;
};
} // namespace mcvcli

#endif
