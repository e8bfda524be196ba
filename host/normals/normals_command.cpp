// "phongcl normals": the normal-weighting comparison runs (docs/NORMALS.md): a table and CSV of each
// scheme's angular error and speed on an analytic surface or a mesh file, the convergence ladder, and a contact
// sheet of renders (one per scheme, the same kernels as "render") with difference heat maps.
#include "normals/normals_command.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cl/cl_renderer.h"
#include "app/command_options.h"
#include "app/output_files.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "image/contact_sheet.h"
#include "image/image_compare.h"
#include "image/image_io.h"
#include "mesh/mesh_io.h"
#include "normals/comparison.h"
#include "normals/face_kernel.h"
#include "render/prepared_scene.h"
#include "render/stats_json.h"
#include "scene/scene_reader.h"

namespace phongcl {
namespace {

struct NormalsArgs {
  std::string mesh, surface = "torus", tessellation = "irregular", weights = "uniform,area,angle,max", csv;
  std::string render, output = "normals_sheet.png", platform, device, isa = "best";
  int resolution = 100, threads = 1, repeat = 3, levels = 5, verify_threads = 0, width = 0, height = 0;
  double offset = 0.0, crease_angle = 180.0, diff_scale = 10.0;
  unsigned long long seed = 1;
  bool convergence = false, no_peer = false, shuffle = false;
};

Image render_sheet(const NormalsArgs& a, const std::vector<std::string>& schemes, bool crease_given) {
  std::vector<std::string> ours;
  for (const auto& s : schemes)
    if (s != "openmesh") ours.push_back(s);
  if (ours.empty()) throw UsageError("--render: needs at least one of uniform, area, angle, max in --weights");
  Scene base = read_scene(a.render);
  SceneOverrides ov;
  ov.width = a.width;
  ov.height = a.height;
  apply_overrides(base, ov);
  ClRenderer renderer(DeviceSelection{a.platform, a.device});
  const auto render_one = [&](Scene s) {
    PreparedScene p = prepare_scene(std::move(s));
    renderer.prepare(p.packed.features);
    RenderStats st;
    LaunchOptions launch;
    Image img = renderer.render(p.packed, launch, st);
    throw_if_interrupted();
    return img;
  };
  std::vector<Image> renders;
  std::vector<std::string> labels;
  for (const auto& scheme : ours) {
    Scene s = base;
    for (Object& o : s.objects) {
      o.normals = scheme_weighting(scheme);
      if (crease_given) o.crease_angle = a.crease_angle;
    }
    renders.push_back(render_one(std::move(s)));
    labels.push_back(scheme + (crease_given ? " crease " + std::to_string(int(std::lround(a.crease_angle))) : ""));
    std::printf("rendered %s on %s\n", scheme.c_str(), renderer.device_name().c_str());
  }
  // Second row: the same scene flat-shaded (geometric normals), then each scheme's difference to the first.
  Scene flat = base;
  for (Object& o : flat.objects) o.shading = Shading::flat;
  std::vector<Image> tiles = renders;
  tiles.push_back(render_one(std::move(flat)));
  labels.push_back("flat shading");
  for (std::size_t k = 1; k < renders.size(); ++k) {
    tiles.push_back(difference_image(renders[k], renders[0], a.diff_scale));
    char buf[96];
    std::snprintf(buf, sizeof buf, "|%s - %s| x%g", ours[k].c_str(), ours[0].c_str(), a.diff_scale);
    labels.push_back(buf);
    const ImageError e = compare_images(renders[k], renders[0]);
    std::printf("%s vs %s: RMSE %.4g, max abs %.4g at (%d, %d)\n", ours[k].c_str(), ours[0].c_str(), e.rmse,
                e.max_abs, e.max_x, e.max_y);
  }
  const Image sheet = contact_sheet(tiles, labels, static_cast<int>(renders.size()));
  std::printf("%s (%dx%d): row 1 one render per scheme, row 2 flat shading and differences x%g\n",
              a.output.c_str(), sheet.width, sheet.height, a.diff_scale);
  return sheet;
}

int run_normals(const NormalsArgs& a, bool crease_given) {
  if (a.resolution < 3 || a.resolution > 20000) throw UsageError("--resolution: expected 3 ... 20000");
  if (a.threads < 1 || a.threads > 256) throw UsageError("--threads: expected 1 ... 256");
  if (a.verify_threads < 0 || a.verify_threads > 256) throw UsageError("--verify-threads: expected 0 ... 256");
  if (a.repeat < 1 || a.repeat > 1000) throw UsageError("--repeat: expected 1 ... 1000");
  if (!(a.crease_angle >= 0.0 && a.crease_angle <= 180.0)) throw UsageError("--crease-angle: expected 0 ... 180");
  if (!std::isfinite(a.offset) || std::fabs(a.offset) > 1e15) throw UsageError("--offset: expected |d| <= 1e15");
  if (!(a.diff_scale > 0.0)) throw UsageError("--diff-scale: expected > 0");
  const std::pair<const char*, normals_detail::VectorIsa> isas[] = {{"best", normals_detail::VectorIsa::best},
                                                                     {"avx512", normals_detail::VectorIsa::avx512},
                                                                     {"avx2", normals_detail::VectorIsa::avx2},
                                                                     {"baseline", normals_detail::VectorIsa::baseline}};
  const auto isa = std::find_if(std::begin(isas), std::end(isas), [&](const auto& p) { return a.isa == p.first; });
  if (isa == std::end(isas)) throw UsageError("--isa: expected best, avx512, avx2 or baseline, got '" + a.isa + "'");
  if (!normals_detail::select_vector_isa(isa->second))
    throw UsageError("--isa " + a.isa + ": this CPU (or build) cannot run it");
  // Outputs are checked before any work and written together at the end (app/output_files.h).
  OutputFiles outputs;
  outputs.add_text("--csv", a.csv);
  if (!a.render.empty()) outputs.add_image("-o", a.output);
  ComparisonOptions opt;
  opt.schemes = parse_scheme_list(a.weights);
  if (!a.no_peer && std::find(opt.schemes.begin(), opt.schemes.end(), "openmesh") == opt.schemes.end())
    opt.schemes.push_back("openmesh");
  opt.crease_angle = a.crease_angle;
  opt.threads = a.threads;
  opt.repeat = a.repeat;
  opt.verify_threads = a.verify_threads;

  SurfaceSpec spec;
  spec.kind = parse_surface_kind(a.surface);
  spec.tessellation = parse_tessellation(a.tessellation);
  spec.resolution = a.resolution;
  spec.offset = a.offset;
  spec.seed = a.seed;

  std::string csv = csv_header();
  if (a.convergence) {
    if (!a.mesh.empty()) throw UsageError("--convergence: needs an analytic --surface, not a mesh file");
    if (a.shuffle) throw UsageError("--shuffle: not with --convergence (the ladder times nothing it reports)");
    const ConvergenceResult r = run_convergence(spec, a.levels, opt);
    for (const auto& l : r.levels) csv += csv_rows(l);
    std::cout << format_convergence(r);
  } else {
    ComparisonInput in;
    if (!a.mesh.empty()) {
      in.mesh = load_mesh(a.mesh);
      for (const std::string& w : in.mesh.warnings) warn(w);
      in.surface = std::filesystem::path(a.mesh).filename().string();
      in.tessellation = "mesh-vs-mean";  // no ground truth: the error columns are against the mean of the schemes
    } else {
      SurfaceMesh s = make_surface(spec);
      in.mesh = std::move(s.mesh);
      in.truth = std::move(s.true_normals);
      in.cell = s.cell;
      in.surface = to_string(spec.kind);
      if (a.offset != 0.0) in.surface += "@" + std::to_string(a.offset);
      in.tessellation = to_string(spec.tessellation);
    }
    if (a.shuffle) shuffle_order(in, a.seed);
    const ComparisonResult r = run_comparison(in, opt);
    csv += csv_rows(r);
    std::cout << format_table(r);
  }
  if (!a.csv.empty()) outputs.stage_text(a.csv, csv);
  if (!a.render.empty()) {
    // The contact sheet renders the scene's own objects with each scheme: the mesh file is in the table only.
    if (!a.mesh.empty())
      warn("--render " + a.render + " renders that scene's own objects with each scheme; the mesh " + a.mesh +
           " is compared in the table above but is not in the renders");
    outputs.stage_image(a.output, render_sheet(a, opt.schemes, crease_given));
  }
  outputs.commit();
  if (!a.csv.empty()) std::printf("wrote %s\n", a.csv.c_str());
  if (!a.render.empty()) std::printf("wrote %s\n", a.output.c_str());
  return exit_ok;
}

}  // namespace

CLI::App* add_normals_command(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<NormalsArgs>();
  CLI::App* sub = app.add_subcommand(
      "normals", "compare vertex-normal weightings (error against closed forms, speed, renders; docs/NORMALS.md)");
  sub->add_option("mesh", args->mesh, "a mesh file (no ground truth: errors against the mean of the schemes)");
  sub->add_option("--surface", args->surface, "analytic surface: sphere, torus (default), ellipsoid");
  sub->add_option("--tessellation", args->tessellation, "regular or irregular (default)");
  sub->add_option("--resolution", args->resolution, "N: torus 2N x N parameter cells; sphere, ellipsoid N x N cells per cube face (default 100)");
  sub->add_option("--offset", args->offset, "translate the surface by (d, d, d)");
  sub->add_option("--seed", args->seed, "seed of the irregular tessellation and of --shuffle (default 1)");
  sub->add_flag("--shuffle", args->shuffle,
                "renumber the vertices and reorder the faces at random (seeded by --seed): a mesh with no locality");
  sub->add_option("--weights", args->weights, "schemes: uniform,area,angle,max (openmesh is added unless --no-peer)");
  sub->add_flag("--no-peer", args->no_peer, "leave out the openmesh row");
  sub->add_option("--crease-angle", args->crease_angle, "split normals at edges sharper than this (default 180)");
  sub->add_option("--csv", args->csv, "write the table as CSV");
  sub->add_option("--threads", args->threads, "threads for phongcl's schemes (default 1)");
  sub->add_option("--verify-threads", args->verify_threads, "also run with this many threads and compare the bits");
  sub->add_option("--isa", args->isa, "vector clone of the face loops: best (default), avx512, avx2, baseline");
  sub->add_option("--repeat", args->repeat, "timed runs per scheme, median reported (default 3)");
  sub->add_flag("--convergence", args->convergence, "run a resolution ladder and fit the order per scheme");
  sub->add_option("--levels", args->levels, "levels of the ladder (default 5: 4 halvings)");
  sub->add_option("--render", args->render, "render this scene once per scheme into a contact sheet");
  sub->add_option("-o,--output", args->output, "contact sheet image (default normals_sheet.png)");
  sub->add_option("--diff-scale", args->diff_scale, "scale of the difference heat maps (default 10)");
  sub->add_option("--width", args->width, "override the scene's camera width");
  sub->add_option("--height", args->height, "override the scene's camera height");
  sub->add_option("--platform", args->platform, "OpenCL platform: index or name substring");
  sub->add_option("--device", args->device, "OpenCL device: index or name substring");
  sub->callback([sub, args, &action]() {
    const bool crease_given = sub->count("--crease-angle") > 0;
    // With a mesh file the analytic surface's options select nothing: say so rather than ignore them silently.
    if (!args->mesh.empty())
      for (const char* o : {"--surface", "--tessellation", "--resolution", "--offset"})
        if (sub->count(o) > 0)
          warn(std::string(o) + " does nothing with a mesh file (" + args->mesh +
               "): it chooses the analytic surface, which the mesh replaces");
    if (args->render.empty())
      for (const char* o : {"--output", "--diff-scale", "--width", "--height", "--platform", "--device"})
        if (sub->count(o) > 0) warn(std::string(o) + " does nothing without --render SCENE");
    action = [args, crease_given](const Invocation&) { return run_normals(*args, crease_given); };
  });
  return sub;
}

}  // namespace phongcl
