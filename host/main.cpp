// phongcl CLI: subcommands render, devices, normals, bench, sweep; help and --version. Parses arguments, calls the
// library, and is the one place that catches errors and maps them to exit codes (core/error.h).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include "bench/kernel_bench.h"
#include "bench/sample_sweep.h"
#include "bench/sweep_plot.h"
#include "bvh/embree_builder.h"
#include "cl/cl_renderer.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/version.h"
#include "image/image_compare.h"
#include "image/image_io.h"
#include "mpi/distributed_render.h"
#include "mpi/distributed_sweep.h"
#include "mpi/mpi_session.h"
#include "mpi/rank_options.h"
#include "normals/normals_command.h"
#include "reference/reference_renderer.h"
#include "render/prepared_scene.h"
#include "render/stats_json.h"

namespace phongcl {
namespace {

using Clock = std::chrono::steady_clock;

struct RenderArgs {
  std::string scene, output, stats, reference, platform, device, kernel_dir, sampling, local_size = "8x8";
  int width = 0, height = 0;
  long long samples = 0;
  bool quiet = false, oracle = false;
};

Sampling parse_sampling(const std::string& s) {
  for (Sampling p : {Sampling::grid, Sampling::stratified, Sampling::random, Sampling::halton, Sampling::sobol})
    if (s == to_string(p)) return p;
  throw UsageError("--sampling: expected grid, stratified, random, halton or sobol, got '" + s + "'");
}

void parse_local_size(const std::string& s, LaunchOptions& opt) {
  int x = 0, y = 0;
  char sep = 0;
  std::istringstream in(s);
  if (!(in >> x >> sep >> y) || sep != 'x' || x <= 0 || y <= 0 || x * y > 4096)
    throw UsageError("--local-size: expected WxH, e.g. 8x8, got '" + s + "'");
  opt.local_x = x;
  opt.local_y = y;
}

int run_render(const RenderArgs& a, const std::string& command) {
  const auto t0 = Clock::now();
  SceneOverrides ov;
  if (a.width < 0 || a.width > 16384 || a.height < 0 || a.height > 16384)
    throw UsageError("--width/--height: expected 1 ... 16384");
  ov.width = a.width;
  ov.height = a.height;
  if (a.samples < 0 || a.samples > 16777216) throw UsageError("--samples: expected 1 ... 16777216");
  ov.samples = static_cast<std::uint32_t>(a.samples);
  if (!a.sampling.empty()) {
    ov.has_sampling = true;
    ov.sampling = parse_sampling(a.sampling);
  }
  LaunchOptions launch;
  parse_local_size(a.local_size, launch);
  launch.progress = !a.quiet;

  // The reference image is read first, so a bad path fails before the render.
  std::optional<Image> reference;
  if (!a.reference.empty()) reference = read_image(a.reference);

  PreparedScene prepared = prepare_scene(a.scene, ov);
  std::optional<std::filesystem::path> kdir;
  if (!a.kernel_dir.empty()) kdir = a.kernel_dir;
  ClRenderer renderer(DeviceSelection{a.platform, a.device}, kdir);

  StatsReport report;
  report.command = command;
  RenderStats& st = report.stats;
  st.seconds = prepared.seconds;
  st.device = renderer.device_name();
  st.platform = renderer.platform_name();
  st.platform_version = renderer.platform_version();
  st.defines = prepared.packed.features.defines();
  st.triangles = prepared.geometry.triangles.size();
  st.point_lights = prepared.lights.samples.size();
  report.samples_used = prepared.lights.samples_used;
  report.width = prepared.scene.camera.width;
  report.height = prepared.scene.camera.height;

  st.seconds.build_kernels = renderer.prepare(prepared.packed.features);
  Image image = render_over_ranks(renderer, prepared.packed, launch, st);
  if (!writes_output()) return exit_ok;  // an MPI rank other than 0: its bands went to rank 0

  if (reference) {
    report.reference_error = compare_images(image, *reference);
    if (!a.quiet)
      std::printf("reference %s: RMSE %.6g, PSNR %.2f dB, max abs error %.6g at (%d, %d)\n", a.reference.c_str(),
                  report.reference_error->rmse, report.reference_error->psnr, report.reference_error->max_abs,
                  report.reference_error->max_x, report.reference_error->max_y);
  }
  if (a.oracle) {
    const auto to = Clock::now();
    Image oracle = render_reference(prepared.scene, prepared.geometry, prepared.lights);
    report.oracle_seconds = std::chrono::duration<double>(Clock::now() - to).count();
    report.oracle_error = compare_images(image, oracle);
    report.oracle_fraction_within = count_within(image, oracle, 1e-4, 1e-4).fraction_within();
    if (!a.quiet)
      std::printf("oracle (double CPU reference, %.2f s): %.4f%% of pixels within 1e-4 + 1e-4|ref|, RMSE %.3g, "
                  "max abs error %.3g at (%d, %d)\n",
                  *report.oracle_seconds, 100.0 * *report.oracle_fraction_within, report.oracle_error->rmse,
                  report.oracle_error->max_abs, report.oracle_error->max_x, report.oracle_error->max_y);
  }
  throw_if_interrupted();
  const auto tw = Clock::now();
  write_image(image, a.output);
  st.seconds.write = std::chrono::duration<double>(Clock::now() - tw).count();
  st.seconds.total = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!a.stats.empty()) write_text_file_atomic(a.stats, stats_json(report));
  if (!a.quiet) {
    const double rays = static_cast<double>(st.primary_rays + st.shadow_rays);
    std::printf("%dx%d, %llu point lights, %.3f s, %.2f Mrays/s, wrote %s\n", report.width, report.height,
                static_cast<unsigned long long>(st.point_lights), st.seconds.render,
                st.seconds.render > 0 ? rays / st.seconds.render * 1e-6 : 0.0, a.output.c_str());
  }
  return exit_ok;
}

struct BenchArgs {
  std::string scene, variants = "packets,scalar", peers, builder = "sah", json, csv, platform, device;
  int width = 0, height = 0, repeat = 5, threads = 0;
  long long samples = 0;
};

void write_outputs(const std::string& json_file, const std::string& json, const std::string& csv_file,
                   const std::string& csv) {
  if (!json_file.empty()) write_text_file_atomic(json_file, json);
  if (!csv_file.empty()) write_text_file_atomic(csv_file, csv);
}

int run_bench(const BenchArgs& a) {
  if (a.repeat < 1) throw UsageError("--repeat: expected at least 1");
  SceneOverrides ov;
  ov.width = a.width;
  ov.height = a.height;
  ov.samples = static_cast<std::uint32_t>(a.samples);
  const auto variants = parse_variants(a.variants);
  if (a.builder != "sah" && a.builder != "embree" && a.builder != "embree-high")
    throw UsageError("--builder: unknown builder '" + a.builder + "' (expected sah, embree or embree-high)");
  const BenchPeers peers = parse_peers(a.peers, a.threads);
  PreparedScene prepared = prepare_scene(a.scene, ov);
  if (a.builder != "sah") {
    // The same scene on Embree's BVH builder (same leaf size and SAH costs), packed into the same node layout.
    const auto t0 = std::chrono::steady_clock::now();
    prepared.bvh = build_bvh_embree(float_triangles(prepared.geometry, kernel_origin(prepared.scene)),
                                    render_bvh_options(), a.builder == "embree-high");
    prepared.seconds.bvh = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    prepared.packed = pack_scene(prepared.scene, prepared.geometry, prepared.lights, prepared.bvh);
  }
  ClRenderer renderer(DeviceSelection{a.platform, a.device});
  BenchReport report = run_kernel_bench(renderer, prepared, variants, a.repeat, peers);
  report.bvh = describe_bvh(a.builder, prepared.seconds.bvh, prepared.bvh);
  std::printf("%s: %dx%d, %zu triangles, %zu point lights, %d repetitions (interleaved), device %s\n",
              a.scene.c_str(), prepared.scene.camera.width, prepared.scene.camera.height,
              prepared.geometry.triangles.size(), prepared.lights.samples.size(), a.repeat,
              renderer.device_name().c_str());
  std::fputs(bench_table(report).c_str(), stdout);
  write_outputs(a.json, bench_json(report, a.scene, renderer.device_name()), a.csv, bench_csv(report));
  return exit_ok;
}

struct SweepArgs {
  std::string scene, samples = "4,16,64,256", sampling = "stratified", reference, json, csv, plot, platform, device;
  int width = 0, height = 0, repeat = 3;
  long long reference_samples = 4096;
};

template <class T, class F>
std::vector<T> parse_list(const std::string& text, const char* option, F parse_one) {
  std::vector<T> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(parse_one(item));
  if (out.empty()) throw UsageError(std::string(option) + ": empty list");
  return out;
}

int run_sweep_command(const SweepArgs& a) {
  SweepOptions o;
  o.samples = parse_list<std::uint32_t>(a.samples, "--samples", [](const std::string& s) {
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (*end || v < 1 || v > 16777216) throw UsageError("--samples: expected counts 1 ... 16777216, got '" + s + "'");
    return static_cast<std::uint32_t>(v);
  });
  o.patterns = parse_list<Sampling>(a.sampling, "--sampling", parse_sampling);
  if (a.reference_samples < 1 || a.reference_samples > 16777216)
    throw UsageError("--reference-samples: expected 1 ... 16777216");
  o.reference_samples = static_cast<std::uint32_t>(a.reference_samples);
  if (!a.reference.empty()) o.reference_image = a.reference;
  o.repeat = a.repeat;
  o.size.width = a.width;
  o.size.height = a.height;
  if (!a.plot.empty()) {
    // Checked before the sweep renders anything.
    check_plot_tool();
    const std::filesystem::path plot(a.plot);
    if (plot.extension() != ".png") throw UsageError("--plot " + a.plot + ": expected a .png file");
    const std::filesystem::path dir = plot.parent_path().empty() ? "." : plot.parent_path();
    if (!std::filesystem::is_directory(dir))
      throw UsageError("--plot " + a.plot + ": the folder " + dir.string() + " does not exist");
  }
  ClRenderer renderer(DeviceSelection{a.platform, a.device});
  const auto pts = run_sweep_over_ranks(renderer, a.scene, o);
  if (!writes_output()) return exit_ok;
  std::printf("%s: error against %s\n", a.scene.c_str(),
              a.reference.empty() ? ("stratified, " + std::to_string(a.reference_samples) + " samples per light").c_str()
                                  : a.reference.c_str());
  std::fputs(sweep_table(pts).c_str(), stdout);
  write_outputs(a.json, sweep_json(pts, a.scene), a.csv, sweep_csv(pts));
  if (!a.plot.empty()) write_sweep_plot(pts, a.plot, a.scene);
  return exit_ok;
}

// Levenshtein distance (insertions, deletions, substitutions of one character each cost 1).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// CLI11 reports a first word that names no subcommand as "A subcommand is required"; name the word instead, with
// the nearest subcommand when one is close (at most half its length away).
std::optional<std::string> unknown_subcommand_message(const CLI::App& app, const std::string& word) {
  std::string best;
  std::size_t best_d = std::string::npos;
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    const std::string& name = sub->get_name();
    if (name == word) return std::nullopt;
    names += (names.empty() ? "" : ", ") + name;
    const std::size_t d = edit_distance(word, name);
    if (d < best_d) best_d = d, best = name;
  }
  std::string msg = "phongcl: unknown command '" + word + "'";
  if (best_d <= std::max<std::size_t>(1, best.size() / 2)) msg += "; did you mean '" + best + "'?";
  return msg + "\nCommands: " + names + " (phongcl --help, phongcl COMMAND --help)";
}

int run(int argc, char** argv) {
  CLI::App app{"phongcl: an OpenCL Phong renderer (SCENE_FORMAT.md version 1)", "phongcl"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("phongcl ") + version_string() + " (commit " + git_commit() + ")",
                       "print the version and the git commit it was built from");
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);

  RenderArgs ra;
  CLI::App* render = app.add_subcommand("render", "render a scene file to an image");
  render->add_option("scene", ra.scene, "scene file (SCENE_FORMAT.md)")->required();
  render->add_option("-o,--output", ra.output, "output image (.png, .jpg: sRGB; .exr, .tif, .hdr: linear)")
      ->required();
  render->add_option("--width", ra.width, "override the camera width");
  render->add_option("--height", ra.height, "override the camera height");
  render->add_option("--samples", ra.samples, "override the sample count of every area and volume light");
  render->add_option("--sampling", ra.sampling, "override the pattern: grid, stratified, random, halton, sobol");
  render->add_option("--stats", ra.stats, "write render statistics as JSON");
  render->add_option("--reference", ra.reference, "compare the linear image with this image (RMSE, PSNR, max)");
  render->add_flag("--oracle", ra.oracle, "also render with the double-precision CPU reference and compare");
  render->add_option("--platform", ra.platform, "OpenCL platform: index or name substring");
  render->add_option("--device", ra.device, "OpenCL device: index or name substring");
  render->add_option("--local-size", ra.local_size, "work-group size WxH (default 8x8)");
  render->add_option("--kernel-dir", ra.kernel_dir, "read kernels from this folder instead of the embedded copies");
  render->add_flag("-q,--quiet", ra.quiet, "print nothing on success");
  add_rank_options(*render);

  CLI::App* devices = app.add_subcommand("devices", "list OpenCL platforms and devices");

  std::function<int()> normals_action;
  add_normals_command(app, normals_action);

  BenchArgs ba;
  CLI::App* bench = app.add_subcommand("bench", "time kernel variants of a scene in one run (medians, ratios)");
  bench->add_option("scene", ba.scene, "scene file")->required();
  bench->add_option("--variants", ba.variants, "comma list of packets|scalar[@WxH] (default packets,scalar)");
  bench->add_option("--repeat", ba.repeat, "repetitions per variant (default 5)");
  bench->add_option("--width", ba.width, "override the camera width");
  bench->add_option("--height", ba.height, "override the camera height");
  bench->add_option("--samples", ba.samples, "override the sample count of area and volume lights");
  bench->add_option("--peer", ba.peers,
                    "comma list: embree-render (the image rendered on the CPU with Embree), embree (the kernel's "
                    "shadow rays traced alone by Embree and by the kernel)");
  bench->add_option("--builder", ba.builder,
                    "BVH builder: sah (the hand-written binned SAH, default), embree or embree-high (rtcBuildBVH)");
  bench->add_option("--threads", ba.threads, "threads of the Embree peers (default: every hardware thread)");
  bench->add_option("--json", ba.json, "write the table as JSON");
  bench->add_option("--csv", ba.csv, "write the table as CSV");
  bench->add_option("--platform", ba.platform, "OpenCL platform: index or name substring");
  bench->add_option("--device", ba.device, "OpenCL device: index or name substring");

  SweepArgs sa;
  CLI::App* sweep = app.add_subcommand("sweep", "speed against error over light-sample counts and patterns");
  sweep->add_option("scene", sa.scene, "scene file")->required();
  sweep->add_option("--samples", sa.samples, "comma list of sample counts (default 4,16,64,256)");
  sweep->add_option("--sampling", sa.sampling, "comma list of patterns (default stratified)");
  sweep->add_option("--reference", sa.reference, "reference image (default: a render with --reference-samples)");
  sweep->add_option("--reference-samples", sa.reference_samples, "samples per light of the reference (4096)");
  sweep->add_option("--repeat", sa.repeat, "repetitions per point (default 3)");
  sweep->add_option("--width", sa.width, "override the camera width");
  sweep->add_option("--height", sa.height, "override the camera height");
  sweep->add_option("--json", sa.json, "write the table as JSON");
  sweep->add_option("--csv", sa.csv, "write the table as CSV");
  sweep->add_option("--plot", sa.plot, "draw error against samples and against seconds (log-log, gnuplot) as PNG");
  sweep->add_option("--platform", sa.platform, "OpenCL platform: index or name substring");
  sweep->add_option("--device", sa.device, "OpenCL device: index or name substring");
  add_rank_options(*sweep);

  if (argc >= 2 && argv[1][0] != '-') {
    const std::string word = argv[1];
    if (word == "help") {
      std::cout << app.help();
      return exit_ok;
    }
    if (const auto msg = unknown_subcommand_message(app, word)) {
      std::cerr << *msg << "\n";
      return exit_usage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_usage;
  }
  if (normals_action) return normals_action();
  if (*render) {
    if (ra.width == 0 && render->count("--width")) throw UsageError("--width: expected 1 ... 16384");
    if (ra.height == 0 && render->count("--height")) throw UsageError("--height: expected 1 ... 16384");
    if (ra.samples == 0 && render->count("--samples")) throw UsageError("--samples: expected 1 ... 16777216");
    return run_render(ra, command);
  }
  if (*bench) return run_bench(ba);
  if (*sweep) return run_sweep_command(sa);
  if (*devices) {
    std::cout << list_devices();
    return exit_ok;
  }
  return exit_usage;
}

}  // namespace
}  // namespace phongcl

int main(int argc, char** argv) {
  phongcl::MpiSession mpi(argc, argv);
  phongcl::install_interrupt_handler();
  try {
    return phongcl::run(argc, argv);
  } catch (const phongcl::Error& e) {
    return phongcl::report_failure(e, e.exit_code());
  } catch (const std::exception& e) {
    return phongcl::report_failure(e, phongcl::exit_internal, "internal error: ");
  }
}
