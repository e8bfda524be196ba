// The format's spellings of its enumerated values (docs/FORMAT.md "Keys"): the one table that the scene reader parses
// with and to_string() prints with, so that the two can never disagree.
#pragma once
#include <cstddef>

#include "scene/scene.h"

namespace phongcl {

template <typename E>
struct Spelling {
  const char* name;
  E value;
};

inline constexpr Spelling<SpecularModel> specular_model_spellings[] = {{"phong", SpecularModel::phong},
                                                                       {"blinn", SpecularModel::blinn}};
inline constexpr Spelling<Shading> shading_spellings[] = {
    {"flat", Shading::flat}, {"gouraud", Shading::gouraud}, {"phong", Shading::phong}};
inline constexpr Spelling<NormalWeighting> normal_weighting_spellings[] = {{"uniform", NormalWeighting::uniform},
                                                                           {"area", NormalWeighting::area},
                                                                           {"angle", NormalWeighting::angle},
                                                                           {"max", NormalWeighting::max},
                                                                           {"file", NormalWeighting::file}};
inline constexpr Spelling<Sampling> sampling_spellings[] = {{"grid", Sampling::grid},
                                                            {"stratified", Sampling::stratified},
                                                            {"random", Sampling::random},
                                                            {"halton", Sampling::halton},
                                                            {"sobol", Sampling::sobol}};
inline constexpr Spelling<LightType> light_type_spellings[] = {{"point", LightType::point},
                                                               {"directional", LightType::directional},
                                                               {"spot", LightType::spot},
                                                               {"area", LightType::area},
                                                               {"volume", LightType::volume}};
// An object's "shape" (a mesh file has a "mesh" key instead, so ShapeKind::mesh has no spelling).
inline constexpr Spelling<ShapeKind> object_shape_spellings[] = {
    {"quad", ShapeKind::quad}, {"sphere", ShapeKind::sphere}, {"box", ShapeKind::box}};
// The "shape" of an area light and of a volume light.
inline constexpr Spelling<LightShape> area_shape_spellings[] = {{"rect", LightShape::rect},
                                                                {"disk", LightShape::disk},
                                                                {"triangle", LightShape::triangle},
                                                                {"mesh", LightShape::mesh}};
inline constexpr Spelling<LightShape> volume_shape_spellings[] = {{"box", LightShape::box},
                                                                  {"sphere", LightShape::sphere}};
// A point light's "falloff": the value says whether the 1/r^2 applies.
inline constexpr Spelling<bool> falloff_spellings[] = {{"inverse_square", true}, {"none", false}};

// The spelling of a value in a table, "?" for a value the table does not have.
template <typename E, std::size_t N>
constexpr const char* spelling_of(const Spelling<E> (&table)[N], E value) {
  for (const Spelling<E>& s : table)
    if (s.value == value) return s.name;
  return "?";
}

}  // namespace phongcl
