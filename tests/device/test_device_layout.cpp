// The struct layout shared by host and kernels (kernels/shared/types.h) is the same on the device: a probe kernel
// reports sizeof and offsets, compared with the host's (render/layout_check.cpp).
#include <gtest/gtest.h>

#include "device_support.h"
#include "render/layout_check.h"

namespace phongcl {

TEST(DeviceLayout, ProbeMatchesHost) {
  const std::vector<unsigned> device = test::device().layout_probe();
  const std::vector<unsigned> host = expected_layout();
  ASSERT_EQ(host.size(), device.size());
  for (std::size_t i = 0; i < host.size(); ++i) EXPECT_EQ(host[i], device[i]) << "layout field " << i;
}

TEST(DeviceLayout, ReportsPlatform) {
  // PoCL is the platform the suite is meant for; the name is printed for the CI log.
  std::printf("OpenCL device: %s (%s)\n", test::device().device_name().c_str(),
              test::device().platform_version().c_str());
  EXPECT_FALSE(test::device().device_name().empty());
}

}  // namespace phongcl
