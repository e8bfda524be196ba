// Tests of Transform (docs/FORMAT.md "Objects", `transform`): M = T * Rz(c) * Ry(b) * Rx(a) * S, rotation senses,
// order of operations, the normal matrix and mirroring.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/scene.h"

namespace phongcl {
namespace {

// Values are O(1) and built from a handful of double operations: 1e-12 is far above their rounding (~1e-16) and far
// below any mistake a wrong order or sign would make (O(1)).
constexpr double tol = 1e-12;

dvec3 apply(const Transform& t, const dvec3& p) { return dvec3(t.matrix() * glm::dvec4(p, 1.0)); }

void expect_near(const dvec3& got, const dvec3& want) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], tol) << "component " << i;
}

TEST(Transform, IdentityByDefault) {
  const Transform t;
  EXPECT_EQ(t.matrix(), glm::dmat4(1.0));
  EXPECT_EQ(t.normal_matrix(), glm::dmat3(1.0));
  EXPECT_FALSE(t.mirrors());
}

TEST(Transform, RotationsAreCounterClockwiseSeenFromThePositiveAxis) {
  Transform rz;
  rz.rotate = {0, 0, 90};
  expect_near(apply(rz, {1, 0, 0}), {0, 1, 0});  // the contract's example: Rz(90) takes +x to +y
  expect_near(apply(rz, {0, 1, 0}), {-1, 0, 0});
  Transform rx;
  rx.rotate = {90, 0, 0};
  expect_near(apply(rx, {0, 1, 0}), {0, 0, 1});  // Rx(90): +y to +z
  Transform ry;
  ry.rotate = {0, 90, 0};
  expect_near(apply(ry, {0, 0, 1}), {1, 0, 0});  // Ry(90): +z to +x
  // A non-right angle against the closed form: Rz(30) takes +x to (cos 30, sin 30, 0).
  Transform r30;
  r30.rotate = {0, 0, 30};
  expect_near(apply(r30, {1, 0, 0}), {std::sqrt(3.0) / 2.0, 0.5, 0});
}

TEST(Transform, MultiplesOfNinetyDegreesAreExact) {
  Transform t;
  t.rotate = {90, -180, 270};
  const glm::dmat4 m = t.matrix();
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_TRUE(m[c][r] == 0.0 || std::abs(m[c][r]) == 1.0) << c << "," << r;
}

TEST(Transform, OrderIsScaleThenXThenYThenZThenTranslate) {
  // Worked by hand for p = (1, 2, 3), scale (2, 3, 4), rotate (90, 90, 90), translate (10, 20, 30):
  //   S:       (2, 6, 12)
  //   Rx(90):  (x, y, z) -> (x, -z, y)  = (2, -12, 6)
  //   Ry(90):  (x, y, z) -> (z, y, -x)  = (6, -12, -2)
  //   Rz(90):  (x, y, z) -> (-y, x, z)  = (12, 6, -2)
  //   T:       (22, 26, 28)
  // Any other order gives a different point (Rz, Ry, Rx applied in the reverse order give (12, -6, 2) + T).
  Transform t;
  t.scale = {2, 3, 4};
  t.rotate = {90, 90, 90};
  t.translate = {10, 20, 30};
  expect_near(apply(t, {1, 2, 3}), {22, 26, 28});
  // Directions (w = 0) ignore the translation.
  expect_near(dvec3(t.matrix() * glm::dvec4(1, 2, 3, 0)), {12, 6, -2});
}

TEST(Transform, GeneralAnglesMatchTheProductOfAxisRotations) {
  // Composing three single-axis transforms by hand must equal the combined one (angles as in conformance.json).
  Transform x, y, z, all;
  x.rotate = {-20, 0, 0};
  y.rotate = {0, 50, 0};
  z.rotate = {0, 0, 10};
  all.scale = {0.9, 0.75, 0.9};
  all.rotate = {-20, 50, 10};
  all.translate = {1.0, -0.1, -0.2};
  const dvec3 p(0.3, -0.7, 1.1);
  const dvec3 want = apply(z, apply(y, apply(x, p * all.scale))) + all.translate;
  expect_near(apply(all, p), want);
}

TEST(Transform, NormalMatrixKeepsNormalsPerpendicular) {
  // A plane with tangent vectors a, b and normal a x b: after the transform, the normal matrix applied to the normal
  // stays perpendicular to the transformed tangents (the defining property of the inverse transpose).
  Transform t;
  t.scale = {0.5, 3.0, -2.0};
  t.rotate = {25, -40, 70};
  t.translate = {1, 2, 3};
  const dvec3 a(1, 2, 0.5), b(-0.3, 0.4, 1.0);
  const glm::dmat3 m3(t.matrix());
  const dvec3 n = t.normal_matrix() * glm::cross(a, b);
  EXPECT_NEAR(glm::dot(n, m3 * a), 0.0, tol * glm::length(n) * 10);
  EXPECT_NEAR(glm::dot(n, m3 * b), 0.0, tol * glm::length(n) * 10);
  // And it is the inverse transpose of M's 3x3 part.
  const glm::dmat3 want = glm::transpose(glm::inverse(m3));
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(t.normal_matrix()[c][r], want[c][r], tol);
}

TEST(Transform, MirrorsWhenTheDeterminantIsNegative) {
  Transform t;
  t.rotate = {30, 60, 90};
  EXPECT_FALSE(t.mirrors());
  t.scale = {-1, 1, 1};
  EXPECT_TRUE(t.mirrors());
  EXPECT_LT(glm::determinant(glm::dmat3(t.matrix())), 0.0);
  t.scale = {-1, -2, 1};
  EXPECT_FALSE(t.mirrors());
  EXPECT_GT(glm::determinant(glm::dmat3(t.matrix())), 0.0);
  t.scale = dvec3(-0.5);
  EXPECT_TRUE(t.mirrors());
  t.scale = dvec3(-1e-200);  // det would underflow to -0 if multiplied out; the parity still says "mirrors"
  EXPECT_TRUE(t.mirrors());
}

}  // namespace
}  // namespace phongcl
