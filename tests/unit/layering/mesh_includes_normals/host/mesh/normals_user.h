// A mesh/ header that reaches into the comparison tool: the layering check must refuse it.
#pragma once
#include "mesh/tri_mesh.h"
#include "normals/face_kernel.h"
