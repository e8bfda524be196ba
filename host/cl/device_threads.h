// How many CPU threads the OpenCL CPU device may use (render and sweep --threads): N ranks on one machine each get
// their share of its cores instead of N times all of them.
#pragma once

namespace phongcl {

// PoCL reads its thread count once, when the platform loads (POCL_MAX_PTHREAD_COUNT in PoCL 3.x, whose pthread
// device then reports that many compute units; POCL_CPU_MAX_CU_COUNT, the name in later versions, is set too but
// was not tested: 3.1 ignores it), so this must run before the first OpenCL call: at argument parsing. An explicit
// environment setting is overridden. Other platforms ignore it.
void limit_device_threads(int threads);

}  // namespace phongcl
