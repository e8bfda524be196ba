// --threads and the set-up mark of distributed subcommands (mpi/rank_options.h).
#include "mpi/rank_options.h"

#include "cl/device_threads.h"
#include "mpi/mpi_session.h"

namespace phongcl {

void add_rank_options(CLI::App& sub) {
  sub.add_option_function<int>(
         "--threads", [](const int& n) { limit_device_threads(n); },
         "CPU threads of the OpenCL device (PoCL), e.g. its share of the cores for each MPI rank on a machine")
      ->check(CLI::Range(1, 4096));
  sub.parse_complete_callback([] { mark_setup_pending(); });
}

}  // namespace phongcl
