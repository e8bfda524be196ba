// The packing of adaptive light sampling (render/adaptive_lights.h).
#include "render/adaptive_lights.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "lights/chunk_order.h"

namespace phongcl {

void make_adaptive(PackedScene& p, const ExpandedLights& lights, const AdaptiveOptions& options) {
  PHONGCL_CHECK(options.min_chunks >= 2 && (options.min_chunks & (options.min_chunks - 1)) == 0,
                "make_adaptive: min_chunks a power of 2, at least 2");
  PHONGCL_CHECK(options.tolerance >= 0.0 && std::isfinite(options.tolerance), "make_adaptive: a tolerance >= 0");
  // p.lights[i] is lights.samples[order[i]]: each light's samples grouped, in Morton order (pack_scene).
  const std::vector<std::uint32_t> order = packet_order(lights);
  PHONGCL_CHECK(order.size() == p.lights.size(), "make_adaptive: packed lights from these samples");
  std::vector<std::uint32_t> singles;                // positions in p.lights of single-sample lights
  std::vector<std::vector<std::uint32_t>> extended;  // per light with M > 1, its positions
  for (std::size_t i = 0; i < order.size();) {
    const std::uint32_t light = lights.samples[order[i]].light;
    std::size_t end = i;
    while (end < order.size() && lights.samples[order[end]].light == light) ++end;
    if (end - i == 1) {
      singles.push_back(static_cast<std::uint32_t>(i));
    } else {
      extended.emplace_back();
      for (std::size_t k = i; k < end; ++k) extended.back().push_back(static_cast<std::uint32_t>(k));
    }
    i = end;
  }
  // The chunks in visiting order, each a list of positions (at most 16), and the ranges.
  std::vector<std::vector<std::uint32_t>> chunks;
  std::vector<PclLightRange> ranges;
  auto add_range = [&](std::vector<std::vector<std::uint32_t>> own, std::uint32_t samples, bool exact) {
    PclLightRange r{};
    r.first = static_cast<pcl_uint>(chunks.size());
    r.chunks = static_cast<pcl_uint>(own.size());
    r.samples = samples;
    r.exact = exact ? 1u : 0u;
    for (auto& c : own) chunks.push_back(std::move(c));
    ranges.push_back(r);
  };
  auto split = [](const std::vector<std::uint32_t>& positions) {
    std::vector<std::vector<std::uint32_t>> out;
    for (std::size_t i = 0; i < positions.size(); i += PCL_PACKET)
      out.emplace_back(positions.begin() + i,
                       positions.begin() + std::min(positions.size(), i + std::size_t(PCL_PACKET)));
    return out;
  };
  if (!singles.empty()) add_range(split(singles), static_cast<std::uint32_t>(singles.size()), true);
  for (const auto& positions : extended) {
    const auto own = split(positions);
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (std::uint32_t i : positions) {
      lo = glm::min(lo, lights.samples[order[i]].position);
      hi = glm::max(hi, lights.samples[order[i]].position);
    }
    std::vector<glm::dvec3> centroids;
    for (const auto& c : own) {
      glm::dvec3 sum(0.0);
      for (std::uint32_t i : c) sum += lights.samples[order[i]].position;
      centroids.push_back(sum / static_cast<double>(c.size()));
    }
    std::vector<std::vector<std::uint32_t>> ordered;
    for (std::uint32_t k : spread_chunk_order(centroids, lo, hi)) ordered.push_back(own[k]);
    add_range(std::move(ordered), static_cast<std::uint32_t>(positions.size()), false);
  }
  p.light_chunks = static_cast<std::uint32_t>(chunks.size());
  p.light_soa.assign(chunks.size() * PCL_LF_COUNT * PCL_PACKET, 0.0f);
  for (std::size_t c = 0; c < chunks.size(); ++c)
    for (std::size_t lane = 0; lane < chunks[c].size(); ++lane)
      store_light_lane(p.light_soa, c * PCL_PACKET + lane, p.lights[chunks[c][lane]]);
  p.light_ranges = std::move(ranges);
  p.adaptive_tolerance = static_cast<float>(options.tolerance);
  p.adaptive_min_chunks = options.min_chunks;
  p.features.adaptive = true;
}

}  // namespace phongcl
