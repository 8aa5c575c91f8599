// Strength laws: Johnson–Cook values, radial return exactness, Jaumann rate objectivity.
#include <gtest/gtest.h>

#include <cmath>

#include "materials/strength/strength.hpp"

using namespace undex;
using namespace undex::strength;

TEST(JohnsonCook, ReferenceValues) {
  JohnsonCook jc;
  jc.A_pa = 792e6, jc.B_pa = 510e6, jc.n = 0.26, jc.C = 0.014, jc.m = 1.03;
  EXPECT_DOUBLE_EQ(jc.yield(0.0, 1.0, 293.0), 792e6);
  EXPECT_NEAR(jc.yield(0.1, 1.0, 293.0), 792e6 + 510e6 * std::pow(0.1, 0.26), 1.0);
  EXPECT_NEAR(jc.yield(0.0, 1000.0, 293.0), 792e6 * (1 + 0.014 * std::log(1000.0)), 1.0);
  EXPECT_NEAR(jc.yield(0.0, 1.0, 1793.0), 0.0, 1e-6);
}

TEST(RadialReturn, ScalesOntoYieldSurfaceInPlaneStrain) {
  Mat2 S;
  S << 300e6, 120e6, 120e6, -100e6;
  const double svm = vonMises<2>(S);
  const double G = 80e9, Y = 0.5 * svm;
  const double dep = radialReturn<2>(G, Y, S);
  EXPECT_NEAR(vonMises<2>(S), Y, 1e-6 * Y);
  EXPECT_NEAR(dep, (svm - Y) / (3 * G), 1e-15);
  Mat2 T = S;
  EXPECT_EQ(radialReturn<2>(G, 2 * Y, T), 0.0);  // inside the surface: untouched
  EXPECT_EQ(T, S);
}

TEST(RadialReturn, UniaxialStrainVonMises) {
  // 1D: S_yy = S_zz = −S_xx/2 ⇒ σ_vM = 1.5 |S_xx|.
  Mat<1> S;
  S(0, 0) = 200e6;
  EXPECT_NEAR(vonMises<1>(S), 300e6, 1e-3);
}

TEST(Jaumann, RigidRotationRotatesStress) {
  // v = ω × x (rigid spin): ε̇ = 0 and Ṡ = W S − S W, i.e. dSxy/dt = ω (Sxx − Syy).
  const double w = 2.0;
  Mat2 L;
  L << 0, -w, w, 0;
  Mat2 S;
  S << 100, 0, 0, -100;
  const Mat2 dS = jaumannRate<2>(80e9, S, L);
  EXPECT_NEAR(dS(0, 1), w * 200, 1e-9);
  EXPECT_NEAR(dS(0, 0), 0.0, 1e-9);
}

TEST(Jaumann, PureShearRate) {
  Mat2 L;
  L << 0, 1e3, 1e3, 0;  // ε̇xy = 1e3 s⁻¹
  const Mat2 dS = jaumannRate<2>(80e9, Mat2::Zero(), L);
  EXPECT_NEAR(dS(0, 1), 2 * 80e9 * 1e3, 1.0);
  EXPECT_NEAR(equivalentStrainRate<2>(L), 2.0 / std::sqrt(3.0) * 1e3, 1e-9);
}
