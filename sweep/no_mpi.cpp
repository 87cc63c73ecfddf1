// run_mpi in a build without MPI (find_package(MPI) found none).
#include <fmt/core.h>

#include "core/error.h"
#include "sweep/mpi_executor.h"

namespace hopperflow::sweep {

bool mpi_built() { return false; }

MpiResult run_mpi(const Plan&, const std::vector<std::size_t>&, const ExecOptions&) {
  throw Error(fmt::format(
      "this hopper was built without MPI, but an MPI launcher started {} copies of it (each would run the whole "
      "sweep): install libopenmpi-dev and rebuild, or use `hopper reproduce --jobs K` or `--task I` instead",
      mpi_launch_size()));
}

}  // namespace hopperflow::sweep
