// Sweep rows dealt over the MPI ranks (bench/distributed_sweep.h).
#include "bench/distributed_sweep.h"

#include <optional>

#include "core/error.h"
#include "image/image_io.h"
#include "mpi/distributed_render.h"
#include "mpi/mpi_session.h"
#include "mpi/task_dealer.h"
#include "mpi/wire.h"
#include "render/prepared_scene.h"

#if PHONGCL_HAVE_MPI
#include <mpi.h>
#endif

namespace phongcl {

std::vector<SweepPoint> run_sweep_over_ranks(ClRenderer& r, const std::filesystem::path& file, const SweepOptions& o,
                                             SweepReference* info) {
#if PHONGCL_HAVE_MPI
  if (!mpi_distributed()) return run_sweep(r, file, o, info);
  if (!o.adaptive.empty()) throw UsageError("sweep --adaptive: not supported over MPI ranks (run it in one process)");
  // Set-up on every rank: a reference image that cannot be read, or a scene that cannot be loaded, fails every rank
  // here, before any rank deals.
  Image reference;
  std::optional<PreparedScene> reference_scene;
  SweepReference ref;
  if (o.reference_image) {
    reference = read_image(*o.reference_image);
    ref.description = o.reference_image->string();
  } else if (!o.exact_reference) {
    reference_scene = prepare_scene(file, sweep_reference_overrides(o));
    ref.description = "stratified, " + std::to_string(o.reference_samples) + " samples per light";
  }
  settle_setup();
  if (reference_scene || o.exact_reference) {
    if (o.exact_reference) {
      // Rank 0 alone: the CPU integrals already use every core of its node.
      if (writes_output()) reference = sweep_exact_reference(r, file, o, &ref);
    } else {
      RenderStats st;
      reference = render_over_ranks(r, reference_scene->packed, LaunchOptions{}, st);
      reference_scene.reset();
    }
    int size[2] = {reference.width, reference.height};
    MPI_Bcast(size, 2, MPI_INT, 0, MPI_COMM_WORLD);
    if (!writes_output()) {
      reference.width = size[0];
      reference.height = size[1];
      reference.rgb.resize(static_cast<std::size_t>(size[0]) * size[1] * 3);
    }
    MPI_Bcast(reference.rgb.data(), static_cast<int>(reference.rgb.size()), MPI_FLOAT, 0, MPI_COMM_WORLD);
  }

  const auto rows = sweep_rows(o);
  std::vector<SweepPoint> points(writes_output() ? rows.size() : 0);
  DealtTasks tasks;
  tasks.count = rows.size();
  tasks.run = [&](std::size_t i, std::vector<char>& out) {
    const SweepPoint p = sweep_point(r, file, o, rows[i].first, rows[i].second, reference);
    put(out, p.sampling);
    put(out, p.samples_requested);
    put(out, p.point_lights);
    put(out, p.shadow_rays);
    put(out, p.median_seconds);
    put(out, p.error);
  };
  tasks.on_result = [&](std::size_t i, int, const char* data, std::size_t bytes) {
    WireReader in(data, bytes);
    SweepPoint& p = points[i];
    p.sampling = in.get_string();
    p.samples_requested = in.get<std::uint32_t>();
    p.point_lights = in.get<std::uint64_t>();
    p.shadow_rays = in.get<std::uint64_t>();
    p.median_seconds = in.get<double>();
    p.error = in.get<ImageError>();
  };
  deal_tasks(tasks);
  // The error-target rows on rank 0 alone: each plans from its own pilot renders before rendering.
  if (writes_output())
    for (const double target : o.error_targets) points.push_back(sweep_target_point(r, file, o, target, reference));
  if (info) *info = ref;
  return points;
#else
  return run_sweep(r, file, o, info);
#endif
}

}  // namespace phongcl
