// The options of a subcommand that runs over MPI ranks (render, sweep): --threads, the CPU device's share of the
// cores for each rank (cl/device_threads.h), and the mark that its set-up failures settle across the ranks
// (mpi/mpi_session.h).
#pragma once
#include <CLI/CLI.hpp>

namespace phongcl {

void add_rank_options(CLI::App& subcommand);

}  // namespace phongcl
