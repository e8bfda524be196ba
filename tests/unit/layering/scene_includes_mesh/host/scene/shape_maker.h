// A scene/ header that includes a mesh header (an arrow back up the data flow): the check must refuse it.
#pragma once
#include "mesh/tri_mesh.h"
#include "scene/scene.h"
