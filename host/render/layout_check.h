// The host's view of the shared struct layout, in the order the layout_probe kernel reports it.
#pragma once
#include <vector>

namespace phongcl {
std::vector<unsigned> expected_layout();
}
