// OpenCL device choice, program build and wavefront launches (cl/cl_renderer.h).
#include "cl/cl_renderer.h"

#include <CL/opencl.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <unistd.h>

#include "cl/cl_error.h"
#include "cl/kernel_source.h"
#include "core/error.h"
#include "core/interrupt.h"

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

struct ClRenderer::Impl {
  cl::Platform platform;
  cl::Device device;
  cl::Context context;
  cl::CommandQueue queue;
  std::optional<std::filesystem::path> kernel_dir;
  std::map<std::string, cl::Program> programs;  // by build options
  cl::Program* current = nullptr;

  cl::Program& build(const std::string& options) {
    auto it = programs.find(options);
    if (it != programs.end()) return it->second;
    const std::string source = assemble_kernel_source("phongcl.cl", kernel_dir);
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

ClRenderer::~ClRenderer() = default;

std::string ClRenderer::device_name() const { return impl_->device.getInfo<CL_DEVICE_NAME>(); }
std::string ClRenderer::platform_name() const { return impl_->platform.getInfo<CL_PLATFORM_NAME>(); }
std::string ClRenderer::platform_version() const { return impl_->platform.getInfo<CL_PLATFORM_VERSION>(); }

double ClRenderer::prepare(const KernelFeatures& features) {
  auto t0 = Clock::now();
  cl_guard([&] {
    impl_->current = &impl_->build(features.build_options() + "-cl-std=CL1.2");
    return 0;
  });
  return seconds_since(t0);
}

Image ClRenderer::render(const PackedScene& s, const LaunchOptions& opt, RenderStats& stats) {
  prepare(s.features);
  return cl_guard([&] {
    const cl::Context& ctx = impl_->context;
    cl::CommandQueue& q = impl_->queue;
    cl::Program& prog = *impl_->current;
    const std::size_t W = s.camera.width, H = s.camera.height, npix = W * H;
    const std::size_t lx = opt.local_x, ly = opt.local_y;

    cl::Buffer nodes = make_buffer(ctx, s.nodes);
    cl::Buffer tri_verts = make_buffer(ctx, s.tri_verts);
    cl::Buffer tris = make_buffer(ctx, s.triangles);
    cl::Buffer objects = make_buffer(ctx, s.objects);
    cl::Buffer positions = make_buffer(ctx, s.positions);
    cl::Buffer normals = make_buffer(ctx, s.normals);
    cl::Buffer colors = make_buffer(ctx, s.colors);
    // Only the light layout the kernel variant reads is uploaded (the other gets a one-element placeholder).
    cl::Buffer lights = make_buffer(ctx, s.features.packets ? std::vector<PclLight>{} : s.lights);
    cl::Buffer light_soa = make_buffer(ctx, s.features.packets ? s.light_soa : std::vector<float>{});
    // The image is rendered in bands of rows: the hit buffer, the colour buffer and the ray counts hold one band,
    // so memory stays O(band) even at 16384 x 16384 (80 bytes of hit record per pixel would be 21 GB there).
    const std::size_t band = round_up(std::max<std::size_t>(1, opt.band_rows), ly);
    const std::size_t band_pixels = W * std::min(band, round_up(H, ly));
    cl::Buffer hits(ctx, CL_MEM_READ_WRITE, sizeof(PclHit) * band_pixels);
    cl::Buffer image(ctx, CL_MEM_WRITE_ONLY, sizeof(cl_float4) * band_pixels);
    cl::Buffer pixel_rays(ctx, CL_MEM_WRITE_ONLY, sizeof(cl_uint) * band_pixels);
    const cl_uint light_count = static_cast<cl_uint>(s.lights.size());
    cl_float4 ambient = {{s.ambient.x, s.ambient.y, s.ambient.z, 0.0f}};
    cl_float4 background = {{s.background.x, s.background.y, s.background.z, 0.0f}};

    auto t_render = Clock::now();
    // Stage 1 (per band): primary hits.
    cl::Kernel primary(prog, "primary_hits");
    primary.setArg(0, sizeof(PclCamera), &s.camera);
    primary.setArg(2, nodes);
    primary.setArg(3, tri_verts);
    primary.setArg(4, tris);
    primary.setArg(5, objects);
    primary.setArg(6, normals);
    primary.setArg(7, hits);

    // Stage 2 (once): gouraud vertex lighting.
    const std::size_t ng = s.gouraud_vertices.size();
    cl::Buffer gslot = make_buffer(ctx, s.gouraud_slot);
    cl::Buffer glight(ctx, CL_MEM_READ_WRITE, sizeof(cl_float4) * std::max<std::size_t>(1, 2 * ng));
    std::uint64_t shadow_rays = 0;
    if (ng > 0) {
      cl::Buffer glist = make_buffer(ctx, s.gouraud_vertices);
      cl::Buffer gobj = make_buffer(ctx, s.gouraud_vertex_object);
      cl::Buffer grays(ctx, CL_MEM_WRITE_ONLY, sizeof(cl_uint) * ng);
      cl::Kernel gk(prog, "gouraud_vertices");
      cl_float4 eye4 = {{s.camera.eye[0], s.camera.eye[1], s.camera.eye[2], 0.0f}};
      int a = 0;
      gk.setArg(a++, eye4);
      gk.setArg(a++, glist);
      gk.setArg(a++, static_cast<cl_uint>(ng));
      gk.setArg(a++, positions);
      gk.setArg(a++, normals);
      gk.setArg(a++, colors);
      gk.setArg(a++, gobj);
      gk.setArg(a++, objects);
      gk.setArg(a++, nodes);
      gk.setArg(a++, tri_verts);
      gk.setArg(a++, lights);
      gk.setArg(a++, light_count);
      gk.setArg(a++, light_soa);
      gk.setArg(a++, static_cast<cl_uint>(s.light_chunks));
      gk.setArg(a++, glight);
      gk.setArg(a++, grays);
      const std::size_t local = 64;
      q.enqueueNDRangeKernel(gk, cl::NullRange, cl::NDRange(round_up(ng, local)), cl::NDRange(local));
      std::vector<cl_uint> r(ng);
      q.enqueueReadBuffer(grays, CL_TRUE, 0, sizeof(cl_uint) * ng, r.data());
      for (auto v : r) shadow_rays += v;
    }

    // Stage 3 (per band): shading.
    cl::Kernel shade(prog, "shade");
    int a = 0;
    shade.setArg(a++, sizeof(PclCamera), &s.camera);
    const int row_arg = a++;
    shade.setArg(a++, hits);
    shade.setArg(a++, tris);
    shade.setArg(a++, objects);
    shade.setArg(a++, positions);
    shade.setArg(a++, normals);
    shade.setArg(a++, colors);
    shade.setArg(a++, nodes);
    shade.setArg(a++, tri_verts);
    shade.setArg(a++, lights);
    shade.setArg(a++, light_count);
    shade.setArg(a++, light_soa);
    shade.setArg(a++, static_cast<cl_uint>(s.light_chunks));
    shade.setArg(a++, gslot);
    shade.setArg(a++, glight);
    shade.setArg(a++, ambient);
    shade.setArg(a++, background);
    shade.setArg(a++, image);
    shade.setArg(a++, pixel_rays);

    Image out(static_cast<int>(W), static_cast<int>(H));
    std::uint64_t nonfinite = 0;
    std::vector<cl_float4> pixels(band_pixels);
    std::vector<cl_uint> rays(band_pixels);
    const bool tty = opt.progress && isatty(STDERR_FILENO);
    bool progress_shown = false;
    for (std::size_t row0 = 0; row0 < H; row0 += band) {
      throw_if_interrupted();
      const std::size_t rows = std::min(band, H - row0);
      const cl::NDRange global(round_up(W, lx), round_up(rows, ly)), local(lx, ly);
      primary.setArg(1, static_cast<cl_uint>(row0));
      shade.setArg(row_arg, static_cast<cl_uint>(row0));
      cl::Event ep, es;
      q.enqueueNDRangeKernel(primary, cl::NullRange, global, local, nullptr, &ep);
      q.enqueueNDRangeKernel(shade, cl::NullRange, global, local, nullptr, &es);
      const std::size_t n = W * rows;
      q.enqueueReadBuffer(image, CL_TRUE, 0, sizeof(cl_float4) * n, pixels.data());
      q.enqueueReadBuffer(pixel_rays, CL_TRUE, 0, sizeof(cl_uint) * n, rays.data());
      stats.stage_seconds_primary.push_back(event_seconds(ep));
      stats.stage_seconds_shade.push_back(event_seconds(es));
      for (std::size_t i = 0; i < n; ++i) {
        shadow_rays += rays[i];
        for (int c = 0; c < 3; ++c) {
          float v = pixels[i].s[c];
          // No pixel is ever NaN or infinite: count and zero them (a kernel bug or overflowing input).
          if (!std::isfinite(v)) {
            ++nonfinite;
            v = 0.0f;
          }
          out.rgb[(row0 * W + i) * 3 + c] = v;
        }
      }
      if (tty && seconds_since(t_render) > 1.0) {
        std::fprintf(stderr, "\rrendering: %3d%%", static_cast<int>(100.0 * (row0 + rows) / H));
        std::fflush(stderr);
        progress_shown = true;
      }
    }
    if (progress_shown) std::fprintf(stderr, "\r               \r");
    throw_if_interrupted();
    stats.seconds.render = seconds_since(t_render);
    stats.shadow_rays = shadow_rays;
    stats.primary_rays = npix;
    stats.nonfinite_pixels = nonfinite;
    return out;
  });
}

std::vector<unsigned> ClRenderer::layout_probe() {
  return cl_guard([&] {
    prepare(KernelFeatures{});
    cl::Buffer out(impl_->context, CL_MEM_WRITE_ONLY, sizeof(cl_uint) * 16);
    cl::Kernel k(*impl_->current, "layout_probe");
    k.setArg(0, out);
    impl_->queue.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(1), cl::NDRange(1));
    std::vector<cl_uint> v(16);
    impl_->queue.enqueueReadBuffer(out, CL_TRUE, 0, sizeof(cl_uint) * 16, v.data());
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
