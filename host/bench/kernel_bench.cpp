// Kernel variant benchmark (bench/kernel_bench.h).
#include "bench/kernel_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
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
    else if (kind == "scalar") v.packets = false;
    else throw UsageError("--variants: unknown variant '" + kind + "' (expected packets or scalar)");
    out.push_back(v);
  }
  if (out.empty()) throw UsageError("--variants: empty list");
  return out;
}

std::vector<BenchRow> run_kernel_bench(ClRenderer& renderer, const PreparedScene& scene,
                                       const std::vector<BenchVariant>& variants, int repeat) {
  std::vector<BenchRow> rows(variants.size());
  // One copy of the scene; only the kernel variant's feature switch differs between renders.
  PackedScene packed = scene.packed;
  std::vector<Image> first_images(variants.size());
  for (std::size_t i = 0; i < variants.size(); ++i) {
    rows[i].variant = variants[i];
    packed.features.packets = variants[i].packets;
    rows[i].build_seconds = renderer.prepare(packed.features);
  }
  // Interleaved repetitions (A B A B ...) so that drift in the machine's load hits every variant alike. Round -1 is
  // an untimed warm-up: PoCL compiles each kernel for its local size at the first launch (0.2-0.4 s).
  for (int rep = -1; rep < repeat; ++rep)
    for (std::size_t i = 0; i < variants.size(); ++i) {
      throw_if_interrupted();
      LaunchOptions opt;
      opt.local_x = variants[i].local_x;
      opt.local_y = variants[i].local_y;
      RenderStats st;
      packed.features.packets = variants[i].packets;
      Image img = renderer.render(packed, opt, st);
      if (rep < 0) {
        first_images[i] = std::move(img);
        continue;
      }
      rows[i].render_seconds.push_back(st.seconds.render);
      rows[i].primary_rays = st.primary_rays;
      rows[i].shadow_rays = st.shadow_rays;
    }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    auto s = rows[i].render_seconds;
    std::sort(s.begin(), s.end());
    rows[i].median_seconds = s.size() % 2 ? s[s.size() / 2] : 0.5 * (s[s.size() / 2 - 1] + s[s.size() / 2]);
    rows[i].mrays_per_second = (rows[i].primary_rays + rows[i].shadow_rays) / rows[i].median_seconds * 1e-6;
    rows[i].ratio_to_first = rows[0].median_seconds / rows[i].median_seconds;
    double m = 0;
    for (std::size_t k = 0; k < first_images[i].rgb.size(); ++k)
      m = std::max(m, static_cast<double>(std::fabs(first_images[i].rgb[k] - first_images[0].rgb[k])));
    rows[i].max_abs_vs_first = m;
  }
  return rows;
}

std::string bench_table(const std::vector<BenchRow>& rows) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%-18s %10s %10s %10s %8s %12s %12s\n", "variant", "median_s", "min_s", "Mrays/s",
                "speedup", "shadow_rays", "max|d|");
  o << line;
  for (const auto& r : rows) {
    const double mn = *std::min_element(r.render_seconds.begin(), r.render_seconds.end());
    std::snprintf(line, sizeof line, "%-18s %10.4f %10.4f %10.2f %8.2f %12llu %12.3g\n", r.variant.name.c_str(),
                  r.median_seconds, mn, r.mrays_per_second, r.ratio_to_first,
                  static_cast<unsigned long long>(r.shadow_rays), r.max_abs_vs_first);
    o << line;
  }
  return o.str();
}

std::string bench_json(const std::vector<BenchRow>& rows, const std::string& scene, const std::string& device) {
  nlohmann::json j;
  j["scene"] = scene;
  j["device"] = device;
  j["version"] = {{"phongcl", PHONGCL_VERSION}, {"commit", PHONGCL_GIT_COMMIT}};
  for (const auto& r : rows)
    j["variants"].push_back({{"name", r.variant.name},
                             {"packets", r.variant.packets},
                             {"local_size", {r.variant.local_x, r.variant.local_y}},
                             {"render_seconds", r.render_seconds},
                             {"median_seconds", r.median_seconds},
                             {"mrays_per_second", r.mrays_per_second},
                             {"speedup_vs_first", r.ratio_to_first},
                             {"build_seconds", r.build_seconds},
                             {"primary_rays", r.primary_rays},
                             {"shadow_rays", r.shadow_rays},
                             {"max_abs_vs_first", r.max_abs_vs_first}});
  return j.dump(2) + "\n";
}

std::string bench_csv(const std::vector<BenchRow>& rows) {
  std::ostringstream o;
  o << "variant,packets,local_x,local_y,median_seconds,mrays_per_second,speedup_vs_first,shadow_rays,"
       "max_abs_vs_first\n";
  for (const auto& r : rows)
    o << r.variant.name << ',' << r.variant.packets << ',' << r.variant.local_x << ',' << r.variant.local_y << ','
      << r.median_seconds << ',' << r.mrays_per_second << ',' << r.ratio_to_first << ',' << r.shadow_rays << ','
      << r.max_abs_vs_first << '\n';
  return o.str();
}

}  // namespace phongcl
