// SIGINT handling: the handler only sets a flag; long work polls it and throws Interrupted, so the normal unwinding
// removes temporary files and no partial output is left: an interrupt leaves no output file.
#pragma once
#include "core/error.h"

namespace phongcl {

class Interrupted : public Error {
 public:
  Interrupted() : Error("interrupted") {}
  int exit_code() const override { return 130; }
};

void install_interrupt_handler();
bool interrupted();
void throw_if_interrupted();

}  // namespace phongcl
