// A tool may include another tool and the core: allowed, so only host/mpi/ranks.h is reported.
#pragma once
#include "normals/comparison.h"
#include "scene/scene.h"
