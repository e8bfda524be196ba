// The "phongcl normals" subcommand (docs/NORMALS.md): registers its options with CLI11 like every subcommand
// (app/commands.h, which declares add_normals_command) and sets `action` to the function main() runs.
#pragma once
#include "app/commands.h"
