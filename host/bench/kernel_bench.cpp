// Kernel variant benchmark (bench/kernel_bench.h).
#include "bench/kernel_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "bench/embree_peer.h"
#include "bvh/bvh4.h"
#include "core/error.h"
#include "core/version.h"
#include "core/interrupt.h"

namespace phongcl {

std::vector<BenchVariant> parse_variants(const std::string& list) {
  std::vector<BenchVariant> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    BenchVariant v;
    v.name = item;
    std::string kind = item;
    const auto at = item.find('@');
    if (at != std::string::npos) {
      kind = item.substr(0, at);
      char x = 0;
      std::istringstream size(item.substr(at + 1));
      if (!(size >> v.local_x >> x >> v.local_y) || x != 'x' || v.local_x <= 0 || v.local_y <= 0)
        throw UsageError("--variants: bad local size in '" + item + "' (expected NAME@WxH)");
    }
    if (kind == "packets") v.packets = true;
    else if (kind == "packets-bvh2") v.bvh4 = false;
    else if (kind == "packets-noshadow") v.shadows = false;
    else if (kind == "scalar") v.packets = false;
    else
      throw UsageError("--variants: unknown variant '" + kind +
                       "' (expected packets, packets-bvh2, packets-noshadow or scalar)");
    out.push_back(v);
  }
  if (out.empty()) throw UsageError("--variants: empty list");
  return out;
}

BvhReport describe_bvh(const std::string& builder, double build_seconds, const Bvh& bvh) {
  BvhReport r;
  r.builder = builder;
  r.build_seconds = build_seconds;
  const BvhStats s = bvh_stats(bvh, render_bvh_options());
  r.sah_cost = s.sah_cost;
  r.nodes = s.nodes;
  r.leaves = s.leaves;
  r.sah_cost4 = bvh4_stats(collapse_bvh4(bvh)).sah_cost;
  return r;
}

BenchPeers parse_peers(const std::string& list, int threads) {
  BenchPeers p;
  p.threads = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item == "embree-render") p.embree_render = true;
    else if (item == "embree") p.embree_rays = true;
    else if (!item.empty()) throw UsageError("--peer: unknown peer '" + item + "' (expected embree, embree-render)");
  }
  if ((p.embree_render || p.embree_rays) && !embree_available())
    throw UsageError("--peer " + list + ": this phongcl was built without Embree (install libembree-dev, rebuild)");
  return p;
}

namespace {
double median_of(std::vector<double> s) {
  std::sort(s.begin(), s.end());
  return s.size() % 2 ? s[s.size() / 2] : 0.5 * (s[s.size() / 2 - 1] + s[s.size() / 2]);
}
}  // namespace

BenchReport run_kernel_bench(ClRenderer& renderer, const PreparedScene& scene,
                             const std::vector<BenchVariant>& requested, int repeat, const BenchPeers& peers) {
  BenchReport report;
  report.peer_threads = peers.threads;
  std::vector<BenchVariant> variants = requested;
  if (peers.embree_render) {
    BenchVariant v;
    v.name = "embree-render";
    v.embree_render = true;
    variants.push_back(v);
  }
  std::vector<BenchRow>& rows = report.rows;
  rows.resize(variants.size());
  // One copy of the scene; only the kernel variant's feature switch differs between renders.
  PackedScene packed = scene.packed;
  std::vector<Image> first_images(variants.size());
  for (std::size_t i = 0; i < variants.size(); ++i) {
    rows[i].variant = variants[i];
    if (variants[i].embree_render) continue;
    packed.features.packets = variants[i].packets;
    packed.features.bvh4 = variants[i].bvh4;
    packed.features.shadows = variants[i].shadows && scene.packed.features.shadows;
    rows[i].build_seconds = renderer.prepare(packed.features);
  }
  std::vector<PclHit> hits;
  if (peers.embree_rays) {
    if (variants[0].embree_render || !variants[0].packets || !variants[0].shadows)
      throw UsageError("--peer embree: the first variant must be a packet variant with shadows (packets...)");
    // The ray peer lists the shadow rays of one primary hit per pixel (ClRenderer::primary_hits).
    if (scene.packed.features.supersampling)
      throw UsageError("--peer embree: the scene uses render.supersampling; the shadow-ray peer compares the rays "
                       "of one sample per pixel (use a copy of the scene without supersampling)");
    packed.features.packets = true;
    packed.features.bvh4 = variants[0].bvh4;
    packed.features.shadows = scene.packed.features.shadows;
    hits = renderer.primary_hits(packed, LaunchOptions{});
    for (const char* name : {"kernel in render", "kernel probe", "embree rtcOccluded16",
                             "embree rtcOccluded1M"}) {
      RayRow r;
      r.name = name;
      report.ray_rows.push_back(r);
    }
  }
  // Interleaved repetitions (A B A B ...) so that drift in the machine's load hits every variant alike. Round -1 is
  // an untimed warm-up: PoCL compiles each kernel for its local size at the first launch (0.2-0.4 s).
  for (int rep = -1; rep < repeat; ++rep) {
    for (std::size_t i = 0; i < variants.size(); ++i) {
      throw_if_interrupted();
      Image img;
      double seconds = 0;
      if (variants[i].embree_render) {
        EmbreeRender er = embree_render(scene.packed, peers.threads);
        img = std::move(er.image);
        seconds = er.seconds;
        rows[i].primary_rays = er.primary_rays;
        rows[i].shadow_rays = er.shadow_rays;
      } else {
        LaunchOptions opt;
        opt.local_x = variants[i].local_x;
        opt.local_y = variants[i].local_y;
        RenderStats st;
        packed.features.packets = variants[i].packets;
        packed.features.bvh4 = variants[i].bvh4;
        packed.features.shadows = variants[i].shadows && scene.packed.features.shadows;
        img = renderer.render(packed, opt, st);
        seconds = st.seconds.render;
        rows[i].primary_rays = st.primary_rays;
        rows[i].shadow_rays = st.shadow_rays;
      }
      if (rep < 0) {
        first_images[i] = std::move(img);
        continue;
      }
      rows[i].render_seconds.push_back(seconds);
    }
    if (peers.embree_rays) {
      throw_if_interrupted();
      // The first variant's shadow rays as they run inside its render: its render seconds less those of the same
      // render without shadow rays (the same shading, primary rays and read-back; warmed up in round -1 too).
      LaunchOptions opt;
      opt.local_x = variants[0].local_x;
      opt.local_y = variants[0].local_y;
      RenderStats st;
      packed.features.packets = true;
      packed.features.bvh4 = variants[0].bvh4;
      packed.features.shadows = false;
      renderer.render(packed, opt, st);
      if (rep < 0) continue;
      const double in_render = rows[0].render_seconds.back() - st.seconds.render;
      packed.features.shadows = scene.packed.features.shadows;
      const ShadowRayTiming t = embree_shadow_rays(renderer, packed, hits, peers.threads);
      const double secs[4] = {in_render, t.kernel_seconds, t.embree16_seconds, t.embree1m_seconds};
      const std::uint64_t disagree[4] = {0, 0, t.disagree16, t.disagree1m};
      for (int k = 0; k < 4; ++k) {
        report.ray_rows[k].seconds.push_back(secs[k]);
        report.ray_rows[k].rays = t.rays;
        report.ray_rows[k].disagree = disagree[k];
      }
      report.ray_packets = t.packets;
      report.rays_blocked = t.blocked;
    }
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].median_seconds = median_of(rows[i].render_seconds);
    rows[i].mrays_per_second = (rows[i].primary_rays + rows[i].shadow_rays) / rows[i].median_seconds * 1e-6;
    rows[i].ratio_to_first = rows[0].median_seconds / rows[i].median_seconds;
    double m = 0;
    for (std::size_t k = 0; k < first_images[i].rgb.size(); ++k)
      m = std::max(m, static_cast<double>(std::fabs(first_images[i].rgb[k] - first_images[0].rgb[k])));
    rows[i].max_abs_vs_first = m;
  }
  for (auto& r : report.ray_rows) {
    r.median_seconds = median_of(r.seconds);
    r.mrays_per_second = r.rays / r.median_seconds * 1e-6;
    r.ratio_to_kernel = r.median_seconds / report.ray_rows[0].median_seconds;  // against "kernel in render"
  }
  return report;
}

std::string bench_table(const BenchReport& report) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "bvh: %s builder, %.3f s, %zu nodes, %zu leaves, SAH cost %.2f (4-wide: %.2f)\n",
                report.bvh.builder.c_str(), report.bvh.build_seconds, report.bvh.nodes, report.bvh.leaves,
                report.bvh.sah_cost, report.bvh.sah_cost4);
  o << line;
  std::snprintf(line, sizeof line, "%-18s %10s %10s %10s %8s %12s %12s\n", "variant", "median_s", "min_s", "Mrays/s",
                "speedup", "shadow_rays", "max|d|");
  o << line;
  for (const auto& r : report.rows) {
    const double mn = *std::min_element(r.render_seconds.begin(), r.render_seconds.end());
    std::snprintf(line, sizeof line, "%-18s %10.4f %10.4f %10.2f %8.2f %12llu %12.3g\n", r.variant.name.c_str(),
                  r.median_seconds, mn, r.mrays_per_second, r.ratio_to_first,
                  static_cast<unsigned long long>(r.shadow_rays), r.max_abs_vs_first);
    o << line;
  }
  if (!report.ray_rows.empty()) {
    std::snprintf(line, sizeof line,
                  "\nshadow rays: %llu rays in %llu packets of <= 16, %llu blocked (kernel), %d threads\n",
                  static_cast<unsigned long long>(report.ray_rows[0].rays),
                  static_cast<unsigned long long>(report.ray_packets),
                  static_cast<unsigned long long>(report.rays_blocked), report.peer_threads);
    o << line;
    std::snprintf(line, sizeof line, "%-22s %10s %10s %10s %12s %12s\n", "tracer", "median_s", "min_s", "Mrays/s",
                  "s/kernel_s", "disagree");
    o << line;
    for (const auto& r : report.ray_rows) {
      const double mn = *std::min_element(r.seconds.begin(), r.seconds.end());
      std::snprintf(line, sizeof line, "%-22s %10.4f %10.4f %10.2f %12.3f %12llu\n", r.name.c_str(), r.median_seconds,
                    mn, r.mrays_per_second, r.ratio_to_kernel, static_cast<unsigned long long>(r.disagree));
      o << line;
    }
  }
  return o.str();
}

std::string bench_json(const BenchReport& report, const std::string& scene, const std::string& device) {
  nlohmann::json j;
  j["scene"] = scene;
  j["device"] = device;
  j["version"] = {{"phongcl", version_string()}, {"commit", git_commit()}};
  j["peer_threads"] = report.peer_threads;
  j["bvh"] = {{"builder", report.bvh.builder},  {"build_seconds", report.bvh.build_seconds},
              {"nodes", report.bvh.nodes},      {"leaves", report.bvh.leaves},
              {"sah_cost", report.bvh.sah_cost}, {"sah_cost_4wide", report.bvh.sah_cost4}};
  for (const auto& r : report.rows)
    j["variants"].push_back({{"name", r.variant.name},
                             {"packets", r.variant.packets},
                             {"embree_render", r.variant.embree_render},
                             {"local_size", {r.variant.local_x, r.variant.local_y}},
                             {"render_seconds", r.render_seconds},
                             {"median_seconds", r.median_seconds},
                             {"mrays_per_second", r.mrays_per_second},
                             {"speedup_vs_first", r.ratio_to_first},
                             {"build_seconds", r.build_seconds},
                             {"primary_rays", r.primary_rays},
                             {"shadow_rays", r.shadow_rays},
                             {"max_abs_vs_first", r.max_abs_vs_first}});
  for (const auto& r : report.ray_rows)
    j["shadow_rays_alone"].push_back({{"tracer", r.name},
                                      {"seconds", r.seconds},
                                      {"median_seconds", r.median_seconds},
                                      {"mrays_per_second", r.mrays_per_second},
                                      {"seconds_vs_kernel", r.ratio_to_kernel},
                                      {"rays", r.rays},
                                      {"disagree_with_kernel", r.disagree}});
  if (!report.ray_rows.empty()) {
    j["ray_packets"] = report.ray_packets;
    j["rays_blocked"] = report.rays_blocked;
  }
  return j.dump(2) + "\n";
}

std::string bench_csv(const BenchReport& report) {
  std::ostringstream o;
  o << "variant,packets,local_x,local_y,median_seconds,mrays_per_second,speedup_vs_first,shadow_rays,"
       "max_abs_vs_first\n";
  for (const auto& r : report.rows)
    o << r.variant.name << ',' << r.variant.packets << ',' << r.variant.local_x << ',' << r.variant.local_y << ','
      << r.median_seconds << ',' << r.mrays_per_second << ',' << r.ratio_to_first << ',' << r.shadow_rays << ','
      << r.max_abs_vs_first << '\n';
  for (const auto& r : report.ray_rows)
    o << "rays:" << r.name << ",,,," << r.median_seconds << ',' << r.mrays_per_second << ',' << 1.0 / r.ratio_to_kernel
      << ',' << r.rays << ',' << r.disagree << '\n';
  return o.str();
}

}  // namespace phongcl
