// The packing of adaptive light sampling (render/adaptive_lights.h).
#include "render/adaptive_lights.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace phongcl {
namespace {

// Interleaves the low 16 bits of x and y (x in the even bits).
std::uint32_t morton2(std::uint32_t x, std::uint32_t y) {
  auto spread = [](std::uint32_t v) {
    v &= 0xffffu;
    v = (v | (v << 8)) & 0x00ff00ffu;
    v = (v | (v << 4)) & 0x0f0f0f0fu;
    v = (v | (v << 2)) & 0x33333333u;
    v = (v | (v << 1)) & 0x55555555u;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

// Whether stratum (i, j) of a k x k grid holds a probe: in each cell (c, r) of 4 x 4 strata the one at offset
// ((r + 2c) mod 4, (c + 2r) mod 4), clamped to the grid, so that a line one stratum wide crosses the probes of every
// fourth cell along it; and on the border of the grid every third stratum ((i + j) mod 3 = 0) and the four corners.
// A point near the edge of a full shadow sees the light as a sliver along the light's border, which the cells'
// probes alone miss (docs/SAMPLING.md "Adaptive sampling").
enum class Probe { none, cell, border };
Probe probe_kind(std::uint32_t i, std::uint32_t j, std::uint32_t k) {
  const std::uint32_t S = PCL_LATTICE_CELL, c = i / S, r = j / S;
  if (i == std::min(S * c + (r + 2 * c) % S, k - 1) && j == std::min(S * r + (c + 2 * r) % S, k - 1))
    return Probe::cell;
  const bool border_i = i == 0 || i == k - 1, border_j = j == 0 || j == k - 1;
  return (border_i && border_j) || ((border_i || border_j) && (i + j) % 3 == 0) ? Probe::border : Probe::none;
}

// The position of border stratum (i, j) along the border, counterclockwise from (0, 0).
std::uint32_t border_position(std::uint32_t i, std::uint32_t j, std::uint32_t k) {
  if (j == 0) return i;
  if (i == k - 1) return (k - 1) + j;
  if (j == k - 1) return 2 * (k - 1) + (k - 1 - i);
  return 3 * (k - 1) + (k - 1 - j);
}

struct Lane {
  std::uint32_t position;  // in p.lights
  float valid;             // the VALID field
};

std::uint32_t lattice_side(std::uint32_t k) {
  const std::uint32_t S = PCL_LATTICE_CELL;
  return (k >= 2 * S && k <= S * PCL_LATTICE_MAX) ? (k + S - 1) / S : 0u;
}

}  // namespace

bool has_adaptive_lights(const ExpandedLights& lights) {
  for (std::uint32_t k : lights.grid_k)
    if (lattice_side(k) != 0) return true;
  return false;
}

void make_adaptive(PackedScene& p, const ExpandedLights& lights, const AdaptiveOptions& options) {
  PHONGCL_CHECK(options.tolerance >= 0.0 && std::isfinite(options.tolerance), "make_adaptive: a tolerance >= 0");
  const std::uint32_t S = PCL_LATTICE_CELL;
  // p.lights[i] is lights.samples[order[i]] (pack_scene): position_of[sample index] = i.
  const std::vector<std::uint32_t> order = packet_order(lights);
  PHONGCL_CHECK(order.size() == p.lights.size() && lights.grid_k.size() == lights.samples_used.size(),
                "make_adaptive: packed lights from these samples");
  std::vector<std::uint32_t> position_of(order.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) position_of[order[i]] = i;
  std::vector<std::uint32_t> first_sample(lights.samples_used.size() + 1, 0);
  for (std::size_t l = 0; l < lights.samples_used.size(); ++l)
    first_sample[l + 1] = first_sample[l] + lights.samples_used[l];
  PHONGCL_CHECK(first_sample.back() == order.size(), "make_adaptive: samples_used adds up to the samples");

  std::vector<std::vector<Lane>> chunks;  // in the kernel's order, at most 16 lanes each
  std::vector<PclLightRange> ranges;
  auto add_chunks = [&](const std::vector<Lane>& lanes) {
    for (std::size_t i = 0; i < lanes.size(); i += PCL_PACKET)
      chunks.emplace_back(lanes.begin() + i, lanes.begin() + std::min(lanes.size(), i + std::size_t(PCL_PACKET)));
  };

  // Every light not on a lattice, in packed (Morton) order: one range traced in full.
  std::vector<Lane> rest_of_scene;
  for (std::uint32_t i = 0; i < order.size(); ++i)
    if (lattice_side(lights.grid_k[lights.samples[order[i]].light]) == 0) rest_of_scene.push_back({i, 1.0f});
  if (!rest_of_scene.empty()) {
    PclLightRange r{};
    r.first = static_cast<pcl_uint>(chunks.size());
    add_chunks(rest_of_scene);
    r.chunks = static_cast<pcl_uint>(chunks.size()) - r.first;
    r.samples = static_cast<pcl_uint>(rest_of_scene.size());
    r.lattice = 0u;
    ranges.push_back(r);
  }
  for (std::size_t light = 0; light < lights.samples_used.size(); ++light) {
    const std::uint32_t h = lattice_side(lights.grid_k[light]);
    if (h == 0) continue;
    const std::uint32_t k = lights.grid_k[light];
    // Strata (i, j), sample j k + i, keyed by Morton code: the probes by their cell's, the others by their cell's
    // and then their own.
    std::vector<std::pair<std::uint64_t, Lane>> probes, border, others;
    for (std::uint32_t j = 0; j < k; ++j)
      for (std::uint32_t i = 0; i < k; ++i) {
        const std::uint32_t c = i / S, r = j / S;
        const Lane lane{position_of[first_sample[light] + j * k + i], lattice_cell_tag(c, r, i % S, j % S)};
        const Probe kind = probe_kind(i, j, k);
        if (kind == Probe::cell)
          probes.emplace_back((std::uint64_t{morton2(c, r)} << 32) | morton2(i, j), lane);
        else if (kind == Probe::border)
          border.emplace_back(border_position(i, j, k), lane);
        else
          others.emplace_back((std::uint64_t{morton2(c, r)} << 32) | morton2(i, j), lane);
      }
    auto by_code = [](const auto& a, const auto& b) { return a.first < b.first; };
    std::sort(probes.begin(), probes.end(), by_code);
    std::sort(border.begin(), border.end(), by_code);
    std::sort(others.begin(), others.end(), by_code);
    PclLightRange r{};
    r.first = static_cast<pcl_uint>(chunks.size());
    std::vector<Lane> lanes;
    for (const auto& e : probes) lanes.push_back(e.second);
    add_chunks(lanes);
    r.probes = static_cast<pcl_uint>(probes.size());
    PHONGCL_CHECK(chunks.size() - r.first == (r.probes + PCL_PACKET - 1) / PCL_PACKET, "make_adaptive: probe chunks");
    lanes.clear();
    for (const auto& e : border) lanes.push_back(e.second);
    add_chunks(lanes);
    r.border = static_cast<pcl_uint>(border.size());
    // One chunk per cell (at most 15 samples besides its probe).
    for (std::size_t i = 0; i < others.size();) {
      std::size_t end = i;
      while (end < others.size() && others[end].first >> 32 == others[i].first >> 32) ++end;
      chunks.emplace_back();
      for (std::size_t e = i; e < end; ++e) chunks.back().push_back(others[e].second);
      i = end;
    }
    r.chunks = static_cast<pcl_uint>(chunks.size()) - r.first;
    r.samples = k * k;
    r.lattice = h;
    ranges.push_back(r);
  }
  p.light_chunks = static_cast<std::uint32_t>(chunks.size());
  p.light_soa.assign(chunks.size() * PCL_LF_COUNT * PCL_PACKET, 0.0f);
  for (std::size_t c = 0; c < chunks.size(); ++c)
    for (std::size_t lane = 0; lane < chunks[c].size(); ++lane) {
      store_light_lane(p.light_soa, c * PCL_PACKET + lane, p.lights[chunks[c][lane].position]);
      p.light_soa[c * PCL_LF_COUNT * PCL_PACKET + PCL_LF_VALID * PCL_PACKET + lane] = chunks[c][lane].valid;
    }
  p.light_ranges = std::move(ranges);
  p.adaptive_tolerance = static_cast<float>(options.tolerance);
  p.adaptive_scene_lights = static_cast<std::uint32_t>(lights.samples_used.size());
  p.features.adaptive = true;
}

}  // namespace phongcl
