// A folder the check has never heard of belongs to the core, so it may not include a tool header either.
#pragma once
#include "bench/kernel_bench.h"
