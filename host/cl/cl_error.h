// OpenCL error codes by name, and the conversion of cl::Error into DeviceError naming the call and the code.
#pragma once
#include <string>

namespace phongcl {

const char* cl_error_name(int code);
[[noreturn]] void throw_cl_error(const std::string& call, int code);

}  // namespace phongcl
