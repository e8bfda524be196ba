// A render dealt out over the MPI ranks by bands of rows (mpi/task_dealer.h), with the same bits as one process:
// every rank loads the scene, builds the BVH and the kernels and runs the gouraud vertex stage itself (the same
// program on the same inputs gives the same floats), then renders the bands it draws; rank 0 places them.
#pragma once
#include "cl/cl_renderer.h"
#include "image/image.h"
#include "render/packed_scene.h"
#include "render/render_stats.h"

namespace phongcl {

// Outside MPI (or with one rank) exactly renderer.render. Under MPI, collective: settles set-up first
// (mpi/mpi_session.h); rank 0 returns the image and fills stats (with ranks and imbalance), the others return an
// empty image. Bands are options.local_y-aligned and about 16 per rank (at most options.band_rows rows), so the last
// band to finish is a small part of each rank's time.
Image render_over_ranks(ClRenderer& renderer, const PackedScene& scene, const LaunchOptions& options,
                        RenderStats& stats);

}  // namespace phongcl
