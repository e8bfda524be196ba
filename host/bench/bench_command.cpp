// `phongcl bench`: kernel variants of one scene timed in one run (bench/kernel_bench.h); outputs checked first.
#include <chrono>
#include <cstdio>

#include "app/command_options.h"
#include "app/commands.h"
#include "app/output_files.h"
#include "bench/kernel_bench.h"
#include "bvh/embree_builder.h"
#include "cl/cl_renderer.h"
#include "core/error.h"
#include "render/prepared_scene.h"

namespace phongcl {
namespace {

struct BenchArgs {
  std::string scene, variants = "packets,scalar", peers, builder = "sah", json, csv, platform, device;
  SceneOptions scene_options;
  int repeat = 5, threads = 0;
};

int run_bench(const BenchArgs& a) {
  check_range("--repeat", a.repeat, 1, 1000000);
  const SceneOverrides ov = scene_overrides(a.scene_options);
  const auto variants = parse_variants(a.variants);
  if (a.builder != "sah" && a.builder != "embree" && a.builder != "embree-high")
    throw UsageError("--builder " + a.builder + ": expected sah, embree or embree-high");
  const BenchPeers peers = parse_peers(a.peers, a.threads);
  OutputFiles outputs;
  outputs.add_text("--json", a.json);
  outputs.add_text("--csv", a.csv);
  ClRenderer renderer(DeviceSelection{a.platform, a.device});
  PreparedScene prepared = prepare_scene(a.scene, ov);
  if (a.builder != "sah") {
    // The same scene on Embree's BVH builder (same leaf size and SAH costs), packed into the same node layout.
    const auto t0 = std::chrono::steady_clock::now();
    prepared.bvh = build_bvh_embree(float_triangles(prepared.geometry, kernel_origin(prepared.scene)),
                                    render_bvh_options(), a.builder == "embree-high");
    prepared.seconds.bvh = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    prepared.packed = pack_scene(prepared.scene, prepared.geometry, prepared.lights, prepared.bvh);
  }
  BenchReport report = run_kernel_bench(renderer, prepared, variants, a.repeat, peers);
  report.bvh = describe_bvh(a.builder, prepared.seconds.bvh, prepared.bvh);
  std::printf("%s: %dx%d, %zu triangles, %zu point lights, %d repetitions (interleaved), device %s\n", a.scene.c_str(),
              prepared.scene.camera.width, prepared.scene.camera.height, prepared.geometry.triangles.size(),
              prepared.lights.samples.size(), a.repeat, renderer.device_name().c_str());
  std::fputs(bench_table(report).c_str(), stdout);
  if (!a.json.empty()) outputs.stage_text(a.json, bench_json(report, a.scene, renderer.device_name()));
  if (!a.csv.empty()) outputs.stage_text(a.csv, bench_csv(report));
  outputs.commit();
  return exit_ok;
}

}  // namespace

CLI::App* add_bench_command(CLI::App& app, CommandAction& action) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand("bench", "time kernel variants of a scene in one run (medians, ratios)");
  sub->add_option("scene", a->scene, "scene file")->required();
  sub->add_option("--variants", a->variants, "comma list of packets|scalar[@WxH] (default packets,scalar)");
  sub->add_option("--repeat", a->repeat, "repetitions per variant (default 5)");
  add_size_options(*sub, a->scene_options);
  sub->add_option("--samples", a->scene_options.samples, "override the sample count of area and volume lights");
  sub->add_option("--peer", a->peers,
                  "comma list: embree-render (the image rendered on the CPU with Embree), embree (the kernel's "
                  "shadow rays traced alone by Embree and by the kernel)");
  sub->add_option("--builder", a->builder,
                  "BVH builder: sah (the hand-written binned SAH, default), embree or embree-high (rtcBuildBVH)");
  sub->add_option("--threads", a->threads, "threads of the Embree peers (default: every hardware thread)");
  sub->add_option("--json", a->json, "write the table as JSON");
  sub->add_option("--csv", a->csv, "write the table as CSV");
  sub->add_option("--platform", a->platform, "OpenCL platform: index or name substring");
  sub->add_option("--device", a->device, "OpenCL device: index or name substring");
  sub->callback([sub, a, &action]() {
    note_given(*sub, a->scene_options);
    action = [a](const Invocation&) { return run_bench(*a); };
  });
  return sub;
}

}  // namespace phongcl
