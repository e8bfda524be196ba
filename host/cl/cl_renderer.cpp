// OpenCL device choice, program build and wavefront launches (cl/cl_renderer.h).
#include "cl/cl_renderer.h"

#include <CL/opencl.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <type_traits>
#include <unistd.h>

#include "cl/cl_error.h"
#include "cl/kernel_source.h"
#include "cl/program_cache.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "render/progress_line.h"

namespace phongcl {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Runs an OpenCL call sequence, turning cl::Error into DeviceError (naming the call and the error code).
template <class F>
auto cl_guard(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const cl::Error& e) {
    throw_cl_error(e.what(), e.err());
  }
}

bool matches(const std::string& selector, std::size_t index, const std::string& name) {
  if (selector.empty()) return true;
  bool numeric = selector.find_first_not_of("0123456789") == std::string::npos;
  if (numeric) return std::stoul(selector) == index;
  return name.find(selector) != std::string::npos;
}

std::vector<cl::Platform> platforms_or_throw() {
  std::vector<cl::Platform> platforms;
  cl_int err = cl::Platform::get(&platforms);
  if (err != CL_SUCCESS || platforms.empty())
    throw DeviceError("no OpenCL platform found (clGetPlatformIDs: " + std::string(cl_error_name(err)) +
                      "); install an ICD such as pocl-opencl-icd");
  return platforms;
}

std::size_t round_up(std::size_t v, std::size_t m) { return (v + m - 1) / m * m; }

template <class T>
cl::Buffer make_buffer(const cl::Context& ctx, const std::vector<T>& data) {
  // An empty array still needs a valid buffer argument: one zeroed element.
  if (data.empty()) {
    T zero{};
    return cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(T), &zero);
  }
  return cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(T) * data.size(),
                    const_cast<T*>(data.data()));
}

double event_seconds(const cl::Event& e) {
  cl_ulong a = e.getProfilingInfo<CL_PROFILING_COMMAND_START>();
  cl_ulong b = e.getProfilingInfo<CL_PROFILING_COMMAND_END>();
  return static_cast<double>(b - a) * 1e-9;
}

}  // namespace

std::string list_devices() {
  return cl_guard([] {
    std::ostringstream out;
    auto platforms = platforms_or_throw();
    for (std::size_t p = 0; p < platforms.size(); ++p) {
      out << "platform " << p << ": " << platforms[p].getInfo<CL_PLATFORM_NAME>() << " ("
          << platforms[p].getInfo<CL_PLATFORM_VERSION>() << ")\n";
      std::vector<cl::Device> devices;
      platforms[p].getDevices(CL_DEVICE_TYPE_ALL, &devices);
      for (std::size_t d = 0; d < devices.size(); ++d)
        out << "  device " << d << ": " << devices[d].getInfo<CL_DEVICE_NAME>() << ", "
            << devices[d].getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>() << " compute units, "
            << (devices[d].getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>() >> 20) << " MiB\n";
    }
    return out.str();
  });
}

struct BandSession;  // below: the state between begin_bands and end_bands

struct ClRenderer::Impl {
  cl::Platform platform;
  cl::Device device;
  cl::Context context;
  cl::CommandQueue queue;
  std::optional<std::filesystem::path> kernel_dir;
  std::map<std::string, cl::Program> programs;  // by build options
  cl::Program* current = nullptr;
  std::unique_ptr<BandSession> bands;

  cl::Program& build(const std::string& options) {
    auto it = programs.find(options);
    if (it != programs.end()) return it->second;
    const std::string source = assemble_kernel_source("phongcl.cl", kernel_dir);
    // A binary from phongcl's own cache first (cl/program_cache.h); any failure with it falls back to the source.
    const std::string key = program_cache_key(source, options, device.getInfo<CL_DEVICE_NAME>(),
                                              device.getInfo<CL_DRIVER_VERSION>());
    if (const auto binary = load_program_binary(key)) {
      try {
        cl::Program cached(context, {device}, cl::Program::Binaries{*binary});
        if (cached.build({device}, options.c_str()) == CL_SUCCESS)
          return programs.emplace(options, std::move(cached)).first->second;
      } catch (const cl::Error&) {
      }
    }
    cl::Program program(context, source);
    cl_int err = CL_SUCCESS;
    try {
      err = program.build({device}, options.c_str());
    } catch (const cl::Error& e) {
      err = e.err();
    }
    if (err != CL_SUCCESS) {
      std::string log;
      try {
        log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device);
      } catch (...) {
      }
      throw KernelBuildError("kernel build failed with " + std::string(cl_error_name(err)) + "\noptions: " +
                             options + "\nbuild log:\n" + log);
    }
    try {
      const auto binaries = program.getInfo<CL_PROGRAM_BINARIES>();
      if (binaries.size() == 1) store_program_binary(key, binaries[0]);
    } catch (const cl::Error&) {
    }
    return programs.emplace(options, std::move(program)).first->second;
  }
};

ClRenderer::ClRenderer(const DeviceSelection& sel, std::optional<std::filesystem::path> kernel_dir)
    : impl_(std::make_unique<Impl>()) {
  cl_guard([&] {
    auto platforms = platforms_or_throw();
    bool found = false;
    for (std::size_t p = 0; p < platforms.size() && !found; ++p) {
      if (!matches(sel.platform, p, platforms[p].getInfo<CL_PLATFORM_NAME>())) continue;
      std::vector<cl::Device> devices;
      try {
        platforms[p].getDevices(CL_DEVICE_TYPE_ALL, &devices);
      } catch (const cl::Error&) {
        continue;
      }
      for (std::size_t d = 0; d < devices.size(); ++d) {
        if (!matches(sel.device, d, devices[d].getInfo<CL_DEVICE_NAME>())) continue;
        impl_->platform = platforms[p];
        impl_->device = devices[d];
        found = true;
        break;
      }
    }
    if (!found)
      throw DeviceError("no OpenCL device matches --platform '" + sel.platform + "' --device '" + sel.device +
                        "' (see 'phongcl devices')");
    impl_->context = cl::Context(impl_->device);
    impl_->queue = cl::CommandQueue(impl_->context, impl_->device, CL_QUEUE_PROFILING_ENABLE);
    impl_->kernel_dir = std::move(kernel_dir);
    return 0;
  });
}

std::string ClRenderer::device_name() const { return impl_->device.getInfo<CL_DEVICE_NAME>(); }
std::string ClRenderer::platform_name() const { return impl_->platform.getInfo<CL_PLATFORM_NAME>(); }
std::string ClRenderer::platform_version() const { return impl_->platform.getInfo<CL_PLATFORM_VERSION>(); }
std::size_t ClRenderer::max_work_group_size() const { return impl_->device.getInfo<CL_DEVICE_MAX_WORK_GROUP_SIZE>(); }

double ClRenderer::prepare(const KernelFeatures& features) {
  auto t0 = Clock::now();
  cl_guard([&] {
    impl_->current = &impl_->build(features.build_options() + "-cl-std=CL1.2");
    return 0;
  });
  return seconds_since(t0);
}

namespace {

// Kernel arguments bound in the order of the kernel's parameter list, written once per launch site: buffers by
// handle, everything else (scalars, vectors, PclCamera) by value.
inline void set_arg(cl::Kernel& k, cl_uint i, const cl::Buffer& b) { k.setArg(i, b); }
template <class T>
void set_arg(cl::Kernel& k, cl_uint i, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  k.setArg(i, sizeof(T), &v);
}
template <class... Args>
cl::Kernel bind(const cl::Program& program, const char* name, const Args&... args) {
  cl::Kernel k(program, name);
  cl_uint i = 0;
  (set_arg(k, i++, args), ...);
  return k;
}

// The scene's device buffers: only what the kernel variant reads gets data (the rest a one-element placeholder).
struct DeviceScene {
  cl::Buffer nodes, packet_nodes, tri_verts, tris, objects, anisotropy, positions, normals, colors, light_soa,
      gouraud_slot, gouraud_light, light_ranges;
  cl_uint light_chunks = 0;
  cl_float4 ambient{}, background{};

  DeviceScene(const cl::Context& ctx, const PackedScene& s)
      : nodes(make_buffer(ctx, s.nodes)),
        packet_nodes(s.features.bvh4 ? make_buffer(ctx, s.nodes4) : nodes),
        tri_verts(make_buffer(ctx, s.tri_verts)),
        tris(make_buffer(ctx, s.triangles)),
        objects(make_buffer(ctx, s.objects)),
        anisotropy(make_buffer(ctx, s.anisotropy)),
        positions(make_buffer(ctx, s.positions)),
        normals(make_buffer(ctx, s.normals)),
        colors(make_buffer(ctx, s.colors)),
        light_soa(make_buffer(ctx, s.light_soa)),
        gouraud_slot(make_buffer(ctx, s.gouraud_slot)),
        gouraud_light(ctx, CL_MEM_READ_WRITE,
                      sizeof(cl_float4) * std::max<std::size_t>(1, 2 * s.gouraud_vertices.size())),
        light_ranges(make_buffer(ctx, s.light_ranges)),
        light_chunks(static_cast<cl_uint>(s.light_chunks)),
        ambient{{s.ambient.x, s.ambient.y, s.ambient.z, 0.0f}},
        background{{s.background.x, s.background.y, s.background.z, 0.0f}} {}
};

// The image is rendered in bands of rows: the hit buffer, the colour buffer and the ray counts hold one band, so
// memory stays O(band) even at 16384 x 16384 (80 bytes of hit record per pixel would be 21 GB there).
struct BandBuffers {
  std::size_t rows = 0, pixels = 0;
  cl::Buffer hits, image, rays, samples;  // samples: light samples visited per pixel (adaptive sampling only)
  BandBuffers(const cl::Context& ctx, const PackedScene& s, const LaunchOptions& opt) {
    rows = round_up(std::max<std::size_t>(1, opt.band_rows), opt.local_y);
    pixels = s.camera.width * std::min(rows, round_up(s.camera.height, opt.local_y));
    hits = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(PclHit) * pixels);
    // With supersampling the shade kernel adds each sub-sample to the band's sum there, so it reads it too.
    image = cl::Buffer(ctx, s.features.supersampling ? CL_MEM_READ_WRITE : CL_MEM_WRITE_ONLY,
                       sizeof(cl_float4) * pixels);
    rays = cl::Buffer(ctx, CL_MEM_WRITE_ONLY, sizeof(cl_uint) * pixels);
    samples = cl::Buffer(ctx, CL_MEM_WRITE_ONLY, sizeof(cl_uint) * (s.features.adaptive ? pixels : 1));
  }
};

template <class T>
std::size_t buffer_bytes(const std::vector<T>& v) {
  return sizeof(T) * std::max<std::size_t>(1, v.size());  // make_buffer's one-element placeholder
}

// The trailing arguments of the kernels with PHONGCL_ADAPTIVE (kernels/phongcl.cl ADAPTIVE_ARGS): the light ranges,
// their count and the tolerance, from argument `first` on.
void bind_adaptive(cl::Kernel& k, cl_uint first, const PackedScene& s, const DeviceScene& d) {
  set_arg(k, first, d.light_ranges);
  set_arg(k, first + 1, static_cast<cl_uint>(s.light_ranges.size()));
  set_arg(k, first + 2, static_cast<cl_float>(s.adaptive_tolerance));
}

// Stage: gouraud vertex lighting, once per render (nothing without gouraud objects). Returns its shadow rays.
// warm_up: a launch with no vertex to light (PoCL compiles the kernel for its local size at the first launch).
std::uint64_t gouraud_stage(const cl::Context& ctx, cl::CommandQueue& q, const cl::Program& prog,
                            const PackedScene& s, DeviceScene& d, bool warm_up = false) {
  const std::size_t ng = warm_up ? 0 : s.gouraud_vertices.size();
  if (s.gouraud_vertices.empty()) return 0;
  cl::Buffer list = make_buffer(ctx, s.gouraud_vertices);
  cl::Buffer object = make_buffer(ctx, s.gouraud_vertex_object);
  cl::Buffer rays(ctx, CL_MEM_WRITE_ONLY, sizeof(cl_uint) * std::max<std::size_t>(ng, 1));
  const cl_float4 eye4 = {{s.camera.eye[0], s.camera.eye[1], s.camera.eye[2], 0.0f}};
  cl::Kernel k = bind(prog, "gouraud_vertices", eye4, list, static_cast<cl_uint>(ng), d.positions, d.normals,
                      d.colors, object, d.objects, d.anisotropy, d.packet_nodes, d.tri_verts, d.light_soa,
                      d.light_chunks, d.gouraud_light, rays);
  if (s.features.adaptive) bind_adaptive(k, 15, s, d);
  const std::size_t local = 64;
  q.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(round_up(std::max<std::size_t>(ng, 1), local)),
                         cl::NDRange(local));
  if (warm_up) {
    q.finish();
    return 0;
  }
  std::vector<cl_uint> r(ng);
  q.enqueueReadBuffer(rays, CL_TRUE, 0, sizeof(cl_uint) * ng, r.data());
  std::uint64_t total = 0;
  for (auto v : r) total += v;
  return total;
}

// One launch over a band of rows: the window's columns (the image width without a window) by `rows`, rounded up
// to the local size. The window's first column is the launch's global offset, so the kernels see the pixel
// coordinates of the full image and give the same bits.
cl::Event launch_band(cl::CommandQueue& q, cl::Kernel& k, const PackedScene& s, std::size_t rows,
                      const LaunchOptions& opt) {
  cl::Event e;
  const std::size_t x0 = opt.window_width > 0 ? opt.window_x : 0;
  const std::size_t w = opt.window_width > 0 ? opt.window_width : s.camera.width;
  q.enqueueNDRangeKernel(k, x0 > 0 ? cl::NDRange(x0, 0) : cl::NullRange,
                         cl::NDRange(round_up(w, opt.local_x), round_up(rows, opt.local_y)),
                         cl::NDRange(opt.local_x, opt.local_y), nullptr, &e);
  return e;
}

// Stage: primary hits of rows [row0, row0 + rows) into the band's hit buffer, for the sub-sample cam.sub.
cl::Event primary_stage(cl::CommandQueue& q, const cl::Program& prog, const PackedScene& s, const PclCamera& cam,
                        const DeviceScene& d, const BandBuffers& band, std::size_t row0, std::size_t rows,
                        const LaunchOptions& opt) {
  cl::Kernel k = bind(prog, "primary_hits", cam, static_cast<cl_uint>(row0), d.nodes, d.tri_verts, d.tris,
                      d.objects, d.normals, band.hits);
  return launch_band(q, k, s, rows, opt);
}

// Stage: shading of the band's hits into its colour and ray-count buffers (with supersampling, sub-sample cam.sub
// is added to the colour sum of the sub-samples before it).
cl::Event shade_stage(cl::CommandQueue& q, const cl::Program& prog, const PackedScene& s, const PclCamera& cam,
                      const DeviceScene& d, const BandBuffers& band, std::size_t row0, std::size_t rows,
                      const LaunchOptions& opt) {
  cl::Kernel k = bind(prog, "shade", cam, static_cast<cl_uint>(row0), band.hits, d.tris, d.objects, d.anisotropy,
                      d.positions, d.normals, d.colors, d.packet_nodes, d.tri_verts, d.light_soa, d.light_chunks,
                      d.gouraud_slot, d.gouraud_light, d.ambient, d.background, band.image,
                      band.rays);
  if (s.features.adaptive) {
    bind_adaptive(k, 19, s, d);
    set_arg(k, 22, band.samples);
  }
  return launch_band(q, k, s, rows, opt);
}

}  // namespace

DeviceMemory device_memory(const PackedScene& s, const LaunchOptions& opt) {
  // The same buffers as DeviceScene and BandBuffers above.
  DeviceMemory m;
  m.scene_bytes = buffer_bytes(s.nodes) + (s.features.bvh4 ? buffer_bytes(s.nodes4) : 0) +
                  buffer_bytes(s.tri_verts) + buffer_bytes(s.triangles) + buffer_bytes(s.objects) +
                  buffer_bytes(s.anisotropy) + buffer_bytes(s.positions) + buffer_bytes(s.normals) +
                  buffer_bytes(s.colors) + buffer_bytes(s.light_soa) + buffer_bytes(s.gouraud_slot) +
                  buffer_bytes(s.light_ranges) +
                  sizeof(cl_float4) * std::max<std::size_t>(1, 2 * s.gouraud_vertices.size());
  const std::size_t rows = round_up(std::max<std::size_t>(1, opt.band_rows), opt.local_y);
  const std::size_t pixels = s.camera.width * std::min(rows, round_up(s.camera.height, opt.local_y));
  m.band_bytes = pixels * (sizeof(PclHit) + sizeof(cl_float4) + sizeof(cl_uint) * (s.features.adaptive ? 2 : 1));
  return m;
}

// The state of a render between begin_bands and end_bands: the scene's buffers and one band's.
struct BandSession {
  const PackedScene& scene;
  LaunchOptions options;
  DeviceScene device;
  BandBuffers band;
  std::vector<cl_float4> pixels;
  std::vector<cl_uint> rays, samples;
  BandSession(const cl::Context& ctx, const PackedScene& s, const LaunchOptions& opt)
      : scene(s), options(opt), device(ctx, s), band(ctx, s, opt), pixels(band.pixels), rays(band.pixels),
        samples(s.features.adaptive ? band.pixels : 0) {}
};

ClRenderer::~ClRenderer() = default;  // here, where BandSession is complete

std::uint64_t ClRenderer::begin_bands(const PackedScene& s, const LaunchOptions& opt, double* warm_up_seconds,
                                      double* gouraud_seconds) {
  prepare(s.features);
  return cl_guard([&] {
    const cl::Context& ctx = impl_->context;
    cl::CommandQueue& q = impl_->queue;
    const cl::Program& prog = *impl_->current;
    const bool windowed = opt.window_width > 0;
    PHONGCL_CHECK(!windowed || (opt.window_x + opt.window_width <= static_cast<int>(s.camera.width) &&
                                opt.window_y + opt.window_height <= static_cast<int>(s.camera.height) &&
                                opt.window_height > 0),
                  "render window inside the image");
    impl_->bands = std::make_unique<BandSession>(ctx, s, opt);
    BandSession& b = *impl_->bands;
    // Warm-up: each stage once on rows past the image's end (every work-item returns at once), so that PoCL's
    // compile for this local size and offset is counted as build_kernels, not as the render.
    const auto t_warm = Clock::now();
    gouraud_stage(ctx, q, prog, s, b.device, /*warm_up=*/true);
    primary_stage(q, prog, s, s.camera, b.device, b.band, s.camera.height, 1, opt);
    shade_stage(q, prog, s, s.camera, b.device, b.band, s.camera.height, 1, opt);
    q.finish();
    if (warm_up_seconds) *warm_up_seconds = seconds_since(t_warm);
    const auto t_gouraud = Clock::now();
    const std::uint64_t rays = gouraud_stage(ctx, q, prog, s, b.device);
    if (gouraud_seconds) *gouraud_seconds = seconds_since(t_gouraud);
    return rays;
  });
}

void ClRenderer::end_bands() { impl_->bands.reset(); }

BandCounts ClRenderer::render_band(std::size_t row0, std::size_t rows, float* rgb, RenderStats& stats) {
  PHONGCL_CHECK(impl_->bands && rows > 0 && rows <= impl_->bands->band.rows, "render_band: a band of begin_bands");
  return cl_guard([&] {
    BandSession& b = *impl_->bands;
    const PackedScene& s = b.scene;
    cl::CommandQueue& q = impl_->queue;
    const cl::Program& prog = *impl_->current;
    const std::size_t W = s.camera.width, n = W * rows;  // the band's buffers are indexed by full-image columns
    // The window's columns (all of them without one); rgb holds CW pixels a row.
    const bool windowed = b.options.window_width > 0;
    const std::size_t x0 = windowed ? b.options.window_x : 0, CW = windowed ? b.options.window_width : W;
    const std::size_t y0 = windowed ? b.options.window_y : 0;
    BandCounts counts;
    // Supersampling (docs/FORMAT.md "Camera"): each band runs the primary and shade stages once per sub-sample,
    // sub = j k + i in order, the shade kernel adding each to the band's colour sum on the device; the host divides
    // the sum by k^2 once. Memory stays one band's, whatever k; the order of the sum is fixed, so the bits do not
    // depend on the run, the band or the local size. The gouraud vertex results of begin_bands serve every band and
    // sub-sample.
    const std::uint32_t k = std::max<std::uint32_t>(1, s.camera.samples);
    const std::uint32_t subsamples = s.features.supersampling ? k * k : 1;
    const float sample_count = static_cast<float>(subsamples);
    for (std::uint32_t sub = 0; sub < subsamples; ++sub) {
      if (sub > 0) throw_if_interrupted();
      PclCamera cam = s.camera;
      cam.sub = sub;
      cl::Event ep = primary_stage(q, prog, s, cam, b.device, b.band, row0, rows, b.options);
      cl::Event es = shade_stage(q, prog, s, cam, b.device, b.band, row0, rows, b.options);
      // The ray counts of each sub-sample are read and summed here (no per-pixel sum that could overflow).
      q.enqueueReadBuffer(b.band.rays, CL_TRUE, 0, sizeof(cl_uint) * n, b.rays.data());
      for (std::size_t r = 0; r < rows; ++r) {
        std::uint64_t row_rays = 0;
        for (std::size_t x = x0; x < x0 + CW; ++x) row_rays += b.rays[r * W + x];
        const std::size_t row = row0 - y0 + r;  // per-row counts for the progress line, where render() asks
        if (row < stats.row_shadow_rays.size()) stats.row_shadow_rays[row] += row_rays;
        counts.shadow_rays += row_rays;
      }
      if (s.features.adaptive) {
        // Adaptive sampling: the light samples each pixel visited, and the pixels that ran the light loop.
        q.enqueueReadBuffer(b.band.samples, CL_TRUE, 0, sizeof(cl_uint) * n, b.samples.data());
        for (std::size_t r = 0; r < rows; ++r)
          for (std::size_t x = x0; x < x0 + CW; ++x) {
            counts.samples_visited += b.samples[r * W + x];
            counts.lit_pixels += b.samples[r * W + x] > 0 ? 1 : 0;
          }
      }
      stats.stage_seconds_primary.push_back(event_seconds(ep));
      stats.stage_seconds_shade.push_back(event_seconds(es));
    }
    q.enqueueReadBuffer(b.band.image, CL_TRUE, 0, sizeof(cl_float4) * n, b.pixels.data());
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t x = 0; x < CW; ++x)
        for (int c = 0; c < 3; ++c) {
          float v = b.pixels[r * W + x0 + x].s[c];
          if (subsamples > 1) v /= sample_count;  // the box filter's mean
          // No pixel is ever NaN or infinite: count and zero them (a kernel bug or overflowing input).
          if (!std::isfinite(v)) {
            ++counts.nonfinite_pixels;
            v = 0.0f;
          }
          rgb[(r * CW + x) * 3 + c] = v;
        }
    return counts;
  });
}

Image ClRenderer::render(const PackedScene& s, const LaunchOptions& opt, RenderStats& stats) {
  const std::size_t W = s.camera.width, H = s.camera.height;
  // The window (the whole image without one): columns [x0, x0 + CW), rows [y0, y0 + CH).
  const bool windowed = opt.window_width > 0;
  const std::size_t x0 = windowed ? opt.window_x : 0, y0 = windowed ? opt.window_y : 0;
  const std::size_t CW = windowed ? opt.window_width : W, CH = windowed ? opt.window_height : H;
  PHONGCL_CHECK(x0 + CW <= W && y0 + CH <= H && CW > 0 && CH > 0, "render window inside the image");
  // begin_bands' warm-up launches are compile time (build_kernels); its gouraud vertex stage is render time.
  double warm = 0, gouraud_seconds = 0;
  std::uint64_t shadow_rays = begin_bands(s, opt, &warm, &gouraud_seconds);
  stats.seconds.build_kernels += warm;
  struct End {
    ClRenderer& r;
    ~End() { r.end_bands(); }
  } end{*this};
  auto t_render = Clock::now();
  const std::size_t band_rows = impl_->bands->band.rows;
  Image out(static_cast<int>(CW), static_cast<int>(CH));
  std::uint64_t nonfinite = 0;
  const std::uint32_t k = std::max<std::uint32_t>(1, s.camera.samples);
  const std::uint32_t subsamples = s.features.supersampling ? k * k : 1;
  stats.row_shadow_rays.assign(CH, 0);
  ProgressLine progress(opt.progress, opt.progress_always, opt.progress_label, opt.row_work, y0, CH,
                        static_cast<double>(CW) / static_cast<double>(W));
  for (std::size_t row0 = y0; row0 < y0 + CH; row0 += band_rows) {
    throw_if_interrupted();
    const std::size_t rows = std::min(band_rows, y0 + CH - row0);
    const BandCounts c = render_band(row0, rows, &out.rgb[(row0 - y0) * CW * 3], stats);
    shadow_rays += c.shadow_rays;
    nonfinite += c.nonfinite_pixels;
    stats.adaptive.samples_visited += c.samples_visited;
    stats.adaptive.lit_pixels += c.lit_pixels;
    const double primary = static_cast<double>(CW) * static_cast<double>(row0 + rows - y0) * subsamples;
    progress.update(row0 + rows, primary + static_cast<double>(shadow_rays), seconds_since(t_render));
  }
  throw_if_interrupted();
  stats.seconds.render = gouraud_seconds + seconds_since(t_render);
  stats.shadow_rays = shadow_rays;
  stats.primary_rays = static_cast<std::uint64_t>(CW * CH) * subsamples;
  stats.nonfinite_pixels = nonfinite;
  if (s.features.adaptive) {
    stats.adaptive.on = true;
    stats.adaptive.tolerance = s.adaptive_tolerance;
    stats.adaptive.full_samples_per_pixel = 0;
    stats.adaptive.lights = s.adaptive_scene_lights;
    for (const PclLightRange& r : s.light_ranges) {
      stats.adaptive.full_samples_per_pixel += r.samples;
      if (r.lattice != 0) ++stats.adaptive.adapted_lights;
    }
  }
  return out;
}

std::vector<PclHit> ClRenderer::primary_hits(const PackedScene& s, const LaunchOptions& opt) {
  prepare(s.features);
  return cl_guard([&] {
    cl::CommandQueue& q = impl_->queue;
    DeviceScene d(impl_->context, s);
    BandBuffers band(impl_->context, s, opt);
    const std::size_t W = s.camera.width, H = s.camera.height;
    std::vector<PclHit> hits(W * H);
    for (std::size_t row0 = 0; row0 < H; row0 += band.rows) {
      const std::size_t rows = std::min(band.rows, H - row0);
      primary_stage(q, *impl_->current, s, s.camera, d, band, row0, rows, opt);
      q.enqueueReadBuffer(band.hits, CL_TRUE, 0, sizeof(PclHit) * W * rows, &hits[row0 * W]);
    }
    return hits;
  });
}

PacketTrace ClRenderer::occluded_packets(const PackedScene& s, const std::vector<glm::vec4>& origins,
                                         const std::vector<glm::vec4>& lanes, bool brute_force) {
  prepare(s.features);
  return cl_guard([&] {
    PHONGCL_CHECK(lanes.size() == origins.size() * PCL_PACKET, "occluded_packets: 16 lanes per packet");
    const std::size_t n = origins.size();
    cl::Buffer o = make_buffer(impl_->context, origins);
    cl::Buffer l = make_buffer(impl_->context, lanes);
    cl::Buffer blocked(impl_->context, CL_MEM_WRITE_ONLY, sizeof(cl_uint) * std::max<std::size_t>(n, 1));
    cl::Buffer tri_verts = make_buffer(impl_->context, s.tri_verts);
    cl::Buffer nodes = brute_force       ? make_buffer(impl_->context, std::vector<PclBvhNode>{})
                       : s.features.bvh4 ? make_buffer(impl_->context, s.nodes4)
                                         : make_buffer(impl_->context, s.nodes);
    cl::Kernel k = brute_force
                       ? bind(*impl_->current, "occluded_packets_brute", tri_verts,
                              static_cast<cl_uint>(s.tri_verts.size() / 3), o, l, static_cast<cl_uint>(n), blocked)
                       : bind(*impl_->current, "occluded_packets", nodes, tri_verts, o, l, static_cast<cl_uint>(n),
                              blocked);
    PacketTrace r;
    r.blocked.resize(n);
    if (n == 0) return r;
    cl::Event e;
    impl_->queue.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(round_up(n, 64)), cl::NDRange(64), nullptr, &e);
    impl_->queue.enqueueReadBuffer(blocked, CL_TRUE, 0, sizeof(cl_uint) * n, r.blocked.data());
    r.seconds = event_seconds(e);
    return r;
  });
}

std::vector<unsigned> ClRenderer::layout_probe() {
  return cl_guard([&] {
    prepare(KernelFeatures{});
    constexpr std::size_t fields = 25;  // kernels/phongcl.cl layout_probe, render/layout_check.cpp
    cl::Buffer out(impl_->context, CL_MEM_WRITE_ONLY, sizeof(cl_uint) * fields);
    cl::Kernel k(*impl_->current, "layout_probe");
    k.setArg(0, out);
    impl_->queue.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(1), cl::NDRange(1));
    std::vector<cl_uint> v(fields);
    impl_->queue.enqueueReadBuffer(out, CL_TRUE, 0, sizeof(cl_uint) * fields, v.data());
    return std::vector<unsigned>(v.begin(), v.end());
  });
}

namespace {
TraceResult read_trace(cl::CommandQueue& q, const cl::Buffer& closest, const cl::Buffer& any, std::size_t n) {
  std::vector<cl_float4> c(n);
  std::vector<cl_uint> a(n);
  q.enqueueReadBuffer(closest, CL_TRUE, 0, sizeof(cl_float4) * n, c.data());
  q.enqueueReadBuffer(any, CL_TRUE, 0, sizeof(cl_uint) * n, a.data());
  TraceResult r;
  for (std::size_t i = 0; i < n; ++i) {
    r.t.push_back(c[i].s[0]);
    std::uint32_t tri;
    std::memcpy(&tri, &c[i].s[1], 4);
    r.triangle.push_back(tri);
    r.any.push_back(static_cast<std::uint8_t>(a[i]));
  }
  return r;
}
}  // namespace

namespace {
// Binds the ray buffers from argument `first` on (origins, dirs, count, closest, any), launches and reads back.
TraceResult launch_trace(const cl::Context& ctx, cl::CommandQueue& q, cl::Kernel& k, int first,
                         const std::vector<glm::vec4>& orig, const std::vector<glm::vec4>& dirs) {
  const std::size_t n = orig.size();
  cl::Buffer o = make_buffer(ctx, orig);
  cl::Buffer d = make_buffer(ctx, dirs);
  cl::Buffer closest(ctx, CL_MEM_WRITE_ONLY, sizeof(cl_float4) * std::max<std::size_t>(n, 1));
  cl::Buffer any(ctx, CL_MEM_WRITE_ONLY, sizeof(cl_uint) * std::max<std::size_t>(n, 1));
  k.setArg(first, o);
  k.setArg(first + 1, d);
  k.setArg(first + 2, static_cast<cl_uint>(n));
  k.setArg(first + 3, closest);
  k.setArg(first + 4, any);
  q.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(round_up(n, 64)), cl::NDRange(64));
  return read_trace(q, closest, any, n);
}
}  // namespace

TraceResult ClRenderer::trace_rays(const std::vector<PclBvhNode>& nodes_h, const std::vector<glm::vec4>& tv,
                                   const std::vector<glm::vec4>& orig, const std::vector<glm::vec4>& dirs) {
  return cl_guard([&] {
    prepare(KernelFeatures{});
    cl::Buffer nodes = make_buffer(impl_->context, nodes_h);
    cl::Buffer tri_verts = make_buffer(impl_->context, tv);
    cl::Kernel k(*impl_->current, "trace_rays");
    k.setArg(0, nodes);
    k.setArg(1, tri_verts);
    return launch_trace(impl_->context, impl_->queue, k, 2, orig, dirs);
  });
}

TraceResult ClRenderer::trace_rays_brute(const std::vector<glm::vec4>& tv, const std::vector<glm::vec4>& orig,
                                         const std::vector<glm::vec4>& dirs) {
  return cl_guard([&] {
    prepare(KernelFeatures{});
    cl::Buffer tri_verts = make_buffer(impl_->context, tv);
    cl::Kernel k(*impl_->current, "trace_rays_brute");
    k.setArg(0, tri_verts);
    k.setArg(1, static_cast<cl_uint>(tv.size() / 3));
    return launch_trace(impl_->context, impl_->queue, k, 2, orig, dirs);
  });
}

}  // namespace phongcl
