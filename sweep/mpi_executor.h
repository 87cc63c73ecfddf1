#pragma once
// run_mpi: one sweep over the ranks of an MPI job (`mpirun -n K hopper
// reproduce ...`, or `srun` with PMI/PMIx). Rank 0 hands out items one at a
// time as ranks ask for work (runs near clogging cost several times more, so
// a static split would leave ranks idle) and runs items itself in between;
// every rank runs its items as `hopper run` processes, claimed like local
// runs. When all are done, only rank 0 goes on (to the merge).
// Built only with MPI (HOPPER_MPI); otherwise mpi_built() is false and
// run_mpi throws, naming the remedy.
#include <string>
#include <vector>

#include "sweep/executor.h"
#include "sweep/plan.h"

namespace hopperflow::sweep {

bool mpi_built();
// True when this process was started by an MPI launcher (mpirun, mpiexec, srun with PMI): OpenMPI's
// OMPI_COMM_WORLD_SIZE, PMIx's PMIX_RANK or PMI's PMI_SIZE is set.
bool mpi_launched();
// The job's size as the launcher says (1 when not launched by MPI).
int mpi_launch_size();
// The number of tasks of the Slurm step this process is one of when srun started it without an MPI
// plugin (`--mpi=none`, Slurm's own default): SLURM_STEP_NUM_TASKS > 1 and no PMI/PMIx rank. Such
// tasks cannot talk to each other; each would run the whole sweep. 0 otherwise (also in a batch
// script, which is one process whatever its --ntasks).
int srun_tasks_without_mpi();

struct MpiResult {
  ExecReport report;        // on rank 0: of all ranks; elsewhere: of this rank
  bool is_root = false;     // this process is rank 0 (only it writes shared outputs)
  int ranks = 1;
  double busy_fraction = 0;  // on rank 0: sum of the ranks' time in runs / (ranks x wall time)
  double cpu_seconds = 0;    // on rank 0: CPU time of all the runs
};

// Initialises MPI, runs the items across the ranks, finalises MPI.
MpiResult run_mpi(const Plan& plan, const std::vector<std::size_t>& items, const ExecOptions& opt);

}  // namespace hopperflow::sweep
