// The normal-weighting comparison runner, its CSV and table, and the convergence ladder
// (docs/NORMALS.md "The comparison").
#include "normals/comparison.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "core/error.h"
#include "lights/sampling.h"
#include "normals/face_kernel.h"
#include "normals/openmesh_peer.h"

namespace phongcl {
namespace {

using glm::dvec3;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool same_bits(const std::vector<dvec3>& a, const std::vector<dvec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(dvec3)) == 0;
}

bool usable(const dvec3& n) { return std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z); }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

NormalWeighting scheme_weighting(const std::string& s) {
  if (s == "uniform") return NormalWeighting::uniform;
  if (s == "area") return NormalWeighting::area;
  if (s == "angle") return NormalWeighting::angle;
  PHONGCL_CHECK(s == "max", "not one of phongcl's schemes");
  return NormalWeighting::max;
}

std::vector<std::string> parse_scheme_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string s;
  while (std::getline(in, s, ',')) {
    if (s.empty()) continue;
    if (s != "uniform" && s != "area" && s != "angle" && s != "max" && s != "openmesh")
      throw UsageError("--weights: expected uniform, area, angle, max or openmesh, got '" + s + "'");
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  }
  if (out.empty()) throw UsageError("--weights: no scheme given");
  return out;
}

void shuffle_order(ComparisonInput& input, std::uint64_t seed) {
  TriMesh& mesh = input.mesh;
  SplitMix64 rng(seed);
  const auto permutation = [&rng](std::size_t n) {
    std::vector<std::uint32_t> p(n);
    for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint32_t>(i);
    for (std::size_t i = n; i > 1; --i) std::swap(p[i - 1], p[rng.next() % i]);
    return p;
  };
  const std::vector<std::uint32_t> old_of = permutation(mesh.positions.size());  // new vertex i was old_of[i]
  std::vector<std::uint32_t> new_of(old_of.size());
  for (std::size_t i = 0; i < old_of.size(); ++i) new_of[old_of[i]] = static_cast<std::uint32_t>(i);
  const auto permuted = [&old_of](const std::vector<dvec3>& v) {
    std::vector<dvec3> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[old_of[i]];
    return out;
  };
  mesh.positions = permuted(mesh.positions);
  for (auto* per_vertex : {&input.truth, &mesh.colors, &mesh.normals})
    if (!per_vertex->empty()) *per_vertex = permuted(*per_vertex);
  const std::vector<std::uint32_t> face_of = permutation(mesh.triangles.size());
  std::vector<std::array<std::uint32_t, 3>> triangles(face_of.size());
  for (std::size_t f = 0; f < face_of.size(); ++f) {
    const auto& t = mesh.triangles[face_of[f]];
    triangles[f] = {new_of[t[0]], new_of[t[1]], new_of[t[2]]};
  }
  mesh.triangles = std::move(triangles);
  input.tessellation += " shuffled";
}

ComparisonResult run_comparison(const ComparisonInput& input, const ComparisonOptions& options) {
  PHONGCL_CHECK(options.repeat >= 1, "repeat < 1");
  const TriMesh& mesh = input.mesh;
  PHONGCL_CHECK(input.truth.empty() || input.truth.size() == mesh.positions.size(), "one true normal per vertex");
  ComparisonResult res;
  res.surface = input.surface;
  res.tessellation = input.tessellation;
  res.vertices = mesh.positions.size();
  res.triangles = mesh.triangles.size();
  res.against_mean = input.truth.empty();
  res.crease_angle = options.crease_angle;
  res.threads = options.threads;

  const bool creases = options.crease_angle < 180.0;
  const VertexNormalIndex index = build_vertex_normal_index(mesh, options.threads);
  res.isolated = index.isolated;
  // Slots: the normals compared. At 180 one per non-isolated vertex; below, one per fan (the fan layout depends
  // on the face normals only, so it is the same for every weighting).
  std::vector<std::uint32_t> slot_vertex;
  if (creases) {
    const CornerNormals layout = compute_vertex_normals(mesh, NormalWeighting::uniform, options.crease_angle);
    slot_vertex = layout.fan_vertex;
    res.crease_edges = layout.crease_edges;
    res.vertices_split = layout.vertices_split;
  } else {
    for (std::size_t v = 0; v < res.vertices; ++v)
      if (index.valence[v] > 0) slot_vertex.push_back(static_cast<std::uint32_t>(v));
  }
  res.slots = slot_vertex.size();

  for (const std::string& scheme : options.schemes) {
    SchemeRow row;
    row.scheme = scheme;
    std::vector<double> seconds;
    if (scheme == "openmesh") {
      PeerRun peer = openmesh_vertex_normals(mesh, options.repeat);
      seconds = peer.seconds;
      row.faces_rejected = peer.faces_rejected;
      row.repeats_identical = peer.bit_identical;
      row.normals.reserve(slot_vertex.size());
      for (const auto v : slot_vertex) row.normals.push_back(peer.normals[v]);
    } else {
      const NormalWeighting w = scheme_weighting(scheme);
      std::vector<dvec3> first;
      // The output buffer is reused across runs, as OpenMesh reuses its normal property (neither row times an
      // allocation); each run still writes every normal from the positions.
      std::vector<dvec3> n;
      for (int r = 0; r < options.repeat; ++r) {
        FallbackCounts fb;
        const auto t0 = Clock::now();
        if (creases)
          n = compute_vertex_normals_robust(mesh, w, options.crease_angle, &fb).normals;
        else
          fb = robust_vertex_normals(mesh, w, index, n);
        seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        if (r == 0) {
          first = n;
          row.fallbacks = fb;
        } else if (!same_bits(first, n)) {
          row.repeats_identical = false;
        }
      }
      if (options.verify_threads > 0 && !creases) {
        const VertexNormalIndex other = build_vertex_normal_index(mesh, options.verify_threads);
        robust_vertex_normals(mesh, w, other, n);
        row.verified_threads = options.verify_threads;
        row.threads_identical = same_bits(first, n);
      }
      if (creases) {
        row.normals = std::move(first);
      } else {
        row.normals.reserve(slot_vertex.size());
        for (const auto v : slot_vertex) row.normals.push_back(first[v]);
      }
    }
    row.median_seconds = median(seconds);
    row.ms_per_mvert = res.vertices ? row.median_seconds * 1e3 / (double(res.vertices) * 1e-6) : 0.0;
    res.rows.push_back(std::move(row));
  }

  // The reference per slot: the true normal, or the normalised mean of phongcl's schemes (all rows when only
  // openmesh was asked for).
  std::vector<dvec3> reference(slot_vertex.size(), dvec3(0.0));
  if (!res.against_mean) {
    for (std::size_t s = 0; s < slot_vertex.size(); ++s) reference[s] = input.truth[slot_vertex[s]];
  } else {
    const bool only_peer = std::all_of(res.rows.begin(), res.rows.end(),
                                       [](const SchemeRow& r) { return r.scheme == "openmesh"; });
    for (const SchemeRow& row : res.rows) {
      if (row.scheme == "openmesh" && !only_peer) continue;
      for (std::size_t s = 0; s < reference.size(); ++s)
        if (usable(row.normals[s])) reference[s] += row.normals[s];
    }
    for (auto& r : reference) r = normals_detail::unit_or_zero(r);
  }
  for (SchemeRow& row : res.rows) {
    std::vector<double> errors;
    errors.reserve(row.normals.size());
    for (std::size_t s = 0; s < row.normals.size(); ++s) {
      const dvec3& n = row.normals[s];
      if (!usable(n)) {
        errors.push_back(NAN);
      } else if (n == dvec3(0.0)) {
        ++row.stats.zero_count;
      } else {
        errors.push_back(angular_error_deg(n, reference[s]));
      }
    }
    const std::size_t zeros = row.stats.zero_count;
    row.stats = summarize_errors(std::move(errors));
    row.stats.zero_count = zeros;
  }
  return res;
}

std::string csv_header() {
  return "surface,tessellation,vertices,scheme,mean_deg,rms_deg,p95_deg,max_deg,nan_count,ms_per_mvert\n";
}

std::string csv_rows(const ComparisonResult& r) {
  std::string out;
  for (const SchemeRow& row : r.rows) {
    out += r.surface + "," + r.tessellation + "," + std::to_string(r.vertices) + "," + row.scheme + "," +
           fmt("%.9g", row.stats.mean) + "," + fmt("%.9g", row.stats.rms) + "," + fmt("%.9g", row.stats.p95) + "," +
           fmt("%.9g", row.stats.max) + "," + std::to_string(row.stats.nan_count + row.stats.zero_count) + "," +
           fmt("%.6g", row.ms_per_mvert) + "\n";
  }
  return out;
}

std::string format_table(const ComparisonResult& r) {
  std::ostringstream o;
  o << r.surface << " (" << r.tessellation << "): " << r.vertices << " vertices, " << r.triangles << " triangles, "
    << r.isolated << " isolated vertices (no normal), crease angle " << r.crease_angle << ", " << r.threads
    << " thread(s), " << normals_detail::active_vector_isa() << " face loops\n";
  if (r.crease_angle < 180.0)
    o << "creases found: " << r.crease_edges << " edges, vertices split: " << r.vertices_split << ", " << r.slots
      << " fans compared\n";
  o << (r.against_mean ? "errors against the normalised mean of the schemes (no ground truth)\n"
                       : "errors against the closed-form normals\n");
  char line[256];
  std::snprintf(line, sizeof line, "%-9s %12s %12s %12s %12s %6s %6s %9s %10s\n", "scheme", "mean_deg", "rms_deg",
                "p95_deg", "max_deg", "nan", "zero", "fallback", "ms/Mvert");
  o << line;
  for (const SchemeRow& row : r.rows) {
    std::snprintf(line, sizeof line, "%-9s %12.6g %12.6g %12.6g %12.6g %6zu %6zu %9zu %10.2f\n", row.scheme.c_str(),
                  row.stats.mean, row.stats.rms, row.stats.p95, row.stats.max, row.stats.nan_count,
                  row.stats.zero_count, row.fallbacks.zero_fans, row.ms_per_mvert);
    o << line;
  }
  for (const SchemeRow& row : r.rows) {
    if (row.faces_rejected) o << row.scheme << ": OpenMesh refused " << row.faces_rejected << " faces\n";
    if (row.fallbacks.zero_fans)
      o << row.scheme << ": fallback for " << row.fallbacks.zero_fans << " all-degenerate fans ("
        << row.fallbacks.face_directions << " face directions, " << row.fallbacks.neighbours << " neighbours, "
        << row.fallbacks.constant << " +z)\n";
    if (!row.repeats_identical) o << row.scheme << ": repeated runs differ in bits!\n";
    if (row.verified_threads)
      o << row.scheme << ": " << row.verified_threads << " threads vs " << r.threads << ": "
        << (row.threads_identical ? "bit-identical" : "DIFFERENT BITS") << "\n";
  }
  return o.str();
}

ConvergenceResult run_convergence(SurfaceSpec spec, int levels, const ComparisonOptions& options) {
  if (levels < 2 || levels > 12) throw UsageError("--levels: expected 2 ... 12");
  ConvergenceResult out;
  const int base = spec.resolution;
  for (int k = 0; k < levels; ++k) {
    spec.resolution = base << k;
    if (spec.resolution > 20000) throw UsageError("--convergence: the ladder passes resolution 20000");
    SurfaceMesh s = make_surface(spec);
    ComparisonInput in{to_string(spec.kind), to_string(spec.tessellation), std::move(s.mesh),
                       std::move(s.true_normals), s.cell};
    out.levels.push_back(run_comparison(in, options));
    for (std::size_t i = 0; i < out.levels.back().rows.size(); ++i) {
      const SchemeRow& row = out.levels.back().rows[i];
      if (k == 0) out.fits.push_back(ConvergenceFit{row.scheme, {}, {}, {}});
      out.fits[i].cell.push_back(s.cell);
      out.fits[i].mean_deg.push_back(row.stats.mean);
      out.fits[i].max_deg.push_back(row.stats.max);
    }
    for (SchemeRow& row : out.levels.back().rows) row.normals = {};  // keep memory flat on long ladders
  }
  for (ConvergenceFit& f : out.fits) {
    f.exact = *std::max_element(f.max_deg.begin(), f.max_deg.end()) < 1e-6;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = double(f.cell.size());
    for (std::size_t i = 0; i < f.cell.size(); ++i) {
      const double x = std::log(f.cell[i]), y = std::log(std::max(f.mean_deg[i], 1e-300));
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    f.order = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  }
  return out;
}

std::string format_convergence(const ConvergenceResult& r) {
  std::ostringstream o;
  if (r.levels.empty()) return "";
  o << "convergence: " << r.levels.front().surface << " (" << r.levels.front().tessellation << "), "
    << r.levels.size() << " levels, " << r.levels.size() - 1 << " halvings of the cell size\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-9s", "scheme");
  o << line;
  for (const auto& l : r.levels) {
    std::snprintf(line, sizeof line, " %12s", ("V=" + std::to_string(l.vertices)).c_str());
    o << line;
  }
  o << "   order (slope of log mean error over log cell size)\n";
  for (const ConvergenceFit& f : r.fits) {
    std::snprintf(line, sizeof line, "%-9s", f.scheme.c_str());
    o << line;
    for (const double e : f.mean_deg) {
      std::snprintf(line, sizeof line, " %12.4e", e);
      o << line;
    }
    if (f.exact)
      std::snprintf(line, sizeof line, "   exact (max error < 1e-6 deg at every level; slope %.2f is rounding)\n",
                    f.order);
    else
      std::snprintf(line, sizeof line, "   %.3f\n", f.order);
    o << line;
  }
  return o.str();
}

}  // namespace phongcl
