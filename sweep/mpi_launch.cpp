// What every build knows: whether an MPI launcher started this process.
#include <cstdlib>
#include <string>

#include "sweep/mpi_executor.h"

namespace hopperflow::sweep {

namespace {
int env_int(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : -1;
}
}  // namespace

bool mpi_launched() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE") ||
         std::getenv("PMI_RANK");
}

int mpi_launch_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_NTASKS"})
    if (int n = env_int(name); n > 0) return n;
  return 1;
}

int srun_tasks_without_mpi() {
  const int n = env_int("SLURM_STEP_NUM_TASKS");
  return n > 1 && !mpi_launched() ? n : 0;
}

}  // namespace hopperflow::sweep
