// `phongcl diff A B`: RMSE, PSNR, max error and the fraction of pixels within --tolerance of two images, and a
// heat map (image/image_diff.h). Exit code 0 when the images compare (no more than --allow of the pixels beyond
// the tolerance), 1 when they differ (as diff and cmp do, for scripts), 3 when one cannot be read or the sizes
// differ, 2 for a usage error.
#include <cmath>
#include <cstdio>

#include "app/command_options.h"
#include "app/commands.h"
#include "app/output_files.h"
#include "core/error.h"
#include "image/image_diff.h"
#include "image/image_io.h"

namespace phongcl {
namespace {

constexpr int exit_images_differ = 1;

struct DiffArgs {
  std::string a, b, heatmap;
  double tolerance = 0.0, allow = 0.0, heatmap_scale = 0.0;
  bool quiet = false;
};

int run_diff(const DiffArgs& d) {
  if (!(d.tolerance >= 0.0) || !std::isfinite(d.tolerance))
    throw UsageError("--tolerance " + std::to_string(d.tolerance) + ": expected a finite value >= 0");
  if (!(d.allow >= 0.0 && d.allow <= 1.0))
    throw UsageError("--allow " + std::to_string(d.allow) + ": expected a fraction 0 ... 1");
  if (!(d.heatmap_scale >= 0.0) || !std::isfinite(d.heatmap_scale))
    throw UsageError("--heatmap-scale " + std::to_string(d.heatmap_scale) + ": expected a finite value > 0");
  OutputFiles outputs;
  outputs.add_image("--heatmap", d.heatmap);
  const Image a = read_image(d.a), b = read_image(d.b);
  if (a.width != b.width || a.height != b.height)
    throw InputError(d.a + " is " + std::to_string(a.width) + "x" + std::to_string(a.height) + " but " + d.b + " is " +
                     std::to_string(b.width) + "x" + std::to_string(b.height));
  const ImageDiff r = diff_images(a, b, d.tolerance);
  const bool same = 1.0 - r.fraction_within() <= d.allow;
  if (!d.quiet) {
    std::printf("%s vs %s (%dx%d, linear values)\n", d.a.c_str(), d.b.c_str(), a.width, a.height);
    std::printf("RMSE %.6g, PSNR %.2f dB, max abs error %.6g at (%d, %d), mean abs error %.6g\n", r.error.rmse,
                r.error.psnr, r.error.max_abs, r.error.max_x, r.error.max_y, r.error.mean_abs);
    std::printf("within %g: %.4f%% of pixels (%zu of %zu): %s\n", d.tolerance, 100.0 * r.fraction_within(), r.within,
                r.pixels, same ? "the images compare" : "the images differ");
  }
  if (!d.heatmap.empty()) {
    // Full scale: as given, else the largest error (an all-black map when the images are equal).
    const double scale = d.heatmap_scale > 0 ? d.heatmap_scale : (r.error.max_abs > 0 ? r.error.max_abs : 1.0);
    outputs.stage_image(d.heatmap, diff_heatmap(a, b, scale));
    outputs.commit();
    if (!d.quiet) std::printf("wrote %s (heat map, full scale %g)\n", d.heatmap.c_str(), scale);
  }
  return same ? exit_ok : exit_images_differ;
}

}  // namespace

CLI::App* add_diff_command(CLI::App& app, CommandAction& action) {
  auto d = std::make_shared<DiffArgs>();
  CLI::App* sub = app.add_subcommand(
      "diff",
      "compare two images: RMSE, PSNR, max error, fraction within a tolerance, heat map (exit 1 if they "
      "differ)");
  sub->add_option("a", d->a, "first image")->required();
  sub->add_option("b", d->b, "second image (the reference)")->required();
  sub->add_option("--tolerance", d->tolerance, "largest per-channel absolute difference that counts as equal (0)");
  sub->add_option("--allow", d->allow, "fraction of pixels that may exceed the tolerance and still compare (0)");
  sub->add_option("--heatmap", d->heatmap, "write the per-pixel error as a heat map image");
  sub->add_option("--heatmap-scale", d->heatmap_scale, "the error at the top of the heat map (default: the max)");
  sub->add_flag("-q,--quiet", d->quiet, "print nothing; the exit code says it");
  sub->callback([d, &action]() { action = [d](const Invocation&) { return run_diff(*d); }; });
  return sub;
}

}  // namespace phongcl
