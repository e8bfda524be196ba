// `phongcl sweep` over the MPI ranks: the reference render dealt by bands (mpi/distributed_render.h) and sent to
// every rank, then the rows (a pattern and a sample count each) dealt to the ranks as they finish; rank 0 puts the
// rows back in table order. Every column but the timing is the one process's (the same images, the same errors).
#pragma once
#include <filesystem>
#include <vector>

#include "bench/sample_sweep.h"

namespace phongcl {

// Outside MPI exactly run_sweep. Under MPI, collective: settles set-up first (mpi/mpi_session.h); rank 0 returns the
// rows, the other ranks an empty list. median_seconds is measured on the rank that rendered the row.
std::vector<SweepPoint> run_sweep_over_ranks(ClRenderer& renderer, const std::filesystem::path& scene_file,
                                             const SweepOptions& options, SweepReference* reference = nullptr);

}  // namespace phongcl
