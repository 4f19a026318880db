// lib/anderson_acceleration (the force witness's Douglas-Rachford rounds): on a linear
// firmly non-expansive map it reaches the plain iteration's fixed point in a fraction of its
// steps; with memory 0 it is the plain iteration bit for bit; on Douglas-Rachford for a
// subspace and the non-negative orthant (the witness's problem in miniature) it ends in the
// intersection, as the plain rounds do, in fewer rounds.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "anderson_acceleration.hpp"

using namespace sj;
using Vector = Eigen::VectorXd;

namespace {

// T(z) = M z + c with M = Q diag(lambda) Q^T, lambda in [0, 0.99]: firmly non-expansive, the
// fixed point (I - M)^-1 c, the plain iteration's error falling as 0.99^k.
struct LinearMap {
  Eigen::MatrixXd m;
  Vector c;
  explicit LinearMap(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    Eigen::MatrixXd a(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) a(i, j) = g(rng);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
    const Eigen::MatrixXd q = qr.householderQ();
    Vector lambda(n);
    for (int i = 0; i < n; ++i) lambda[i] = 0.99 * i / (n - 1);
    m = q * lambda.asDiagonal() * q.transpose();
    c = Vector::NullaryExpr(n, [&]() { return g(rng); });
  }
  Vector step(const Vector& z) const { return m * z + c - z; }
  Vector fixed_point() const { return (Eigen::MatrixXd::Identity(m.rows(), m.cols()) - m).lu().solve(c); }
};

// Steps until |g| <= tol |g(z0)|, at most `limit`.
int steps_to(const LinearMap& t, int memory, double tol, int limit, Vector& z, int& rejected) {
  AndersonAcceleration aa(memory);
  z = Vector::Zero(t.c.size());
  const double g0 = t.step(z).norm();
  for (int k = 0; k < limit; ++k) {
    const Vector g = t.step(z);
    if (g.norm() <= tol * g0) return k;
    aa.next(z, g, rejected);
  }
  return limit;
}

}  // namespace

TEST(AndersonAcceleration, ALinearContractionConvergesInAFractionOfThePlainSteps) {
  const LinearMap t(60, 7);
  Vector plain, fast;
  int rejected_plain = 0, rejected = 0;
  const int n_plain = steps_to(t, 0, 1e-9, 100000, plain, rejected_plain);
  const int n_fast = steps_to(t, 5, 1e-9, 100000, fast, rejected);
  EXPECT_GT(n_plain, 1500);  // 0.99^k = 1e-9: k ~ 2,060
  EXPECT_LT(n_fast, n_plain / 5) << n_fast << " against " << n_plain;
  EXPECT_EQ(rejected_plain, 0);
  const Vector star = t.fixed_point();
  EXPECT_LT((fast - star).norm(), 1e-6 * star.norm());
  EXPECT_LT((plain - star).norm(), 1e-6 * star.norm());
}

TEST(AndersonAcceleration, MemoryZeroIsThePlainIterationExactly) {
  const LinearMap t(20, 3);
  AndersonAcceleration aa(0);
  Vector z = Vector::Zero(20), y = z;
  int rejected = 0;
  for (int k = 0; k < 50; ++k) {
    aa.next(z, t.step(z), rejected);
    y = y + t.step(y);
  }
  EXPECT_EQ((z - y).norm(), 0.0);
  EXPECT_EQ(rejected, 0);
}

TEST(AndersonAcceleration, DouglasRachfordForASubspaceAndTheOrthantEndsInTheIntersection) {
  // {x: A x = b} and x >= 0 in R^200, A 150 x 200 Gaussian, b = A x0 with x0 >= 0 half zeros
  // (so they meet, on the orthant's boundary); from a random z the round y = P_S(z), z +=
  // P_+(2 y - z) - y, stopped when y >= -1e-10. Five instances: the accelerated rounds end in
  // the intersection as the plain ones do, in fewer rounds on every instance (on these, 1.4-2.2x).
  long plain_total = 0, fast_total = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0.1, 1.0);
    const int n = 200, m = 150;
    Eigen::MatrixXd a(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) a(i, j) = g(rng);
    Vector x0(n);
    for (int j = 0; j < n; ++j) x0[j] = j % 2 == 0 ? 0.0 : u(rng);
    const Vector b = a * x0;
    const Vector z0 = Vector::NullaryExpr(n, [&]() { return 3 * g(rng); });
    const Eigen::MatrixXd pinv = a.transpose() * (a * a.transpose()).inverse();
    auto rounds = [&](int memory, Vector& y, int& rejected) {
      AndersonAcceleration aa(memory);
      Vector z = z0;
      for (int k = 1; k <= 100000; ++k) {
        y = z - pinv * (a * z - b);
        if (y.minCoeff() >= -1e-10) return k;
        const Vector x = (2 * y - z).cwiseMax(0.0);
        aa.next(z, x - y, rejected);
      }
      return -1;
    };
    Vector y_plain, y_fast;
    int rejected_plain = 0, rejected = 0;
    const int plain = rounds(0, y_plain, rejected_plain), fast = rounds(5, y_fast, rejected);
    ASSERT_GT(plain, 0) << "seed " << seed;
    ASSERT_GT(fast, 0) << "seed " << seed;
    EXPECT_LT(fast, plain) << "seed " << seed << ": " << fast << " against " << plain << " (" << rejected
                           << " rejected)";
    EXPECT_EQ(rejected_plain, 0);
    for (const Vector* y : {&y_plain, &y_fast}) {
      EXPECT_LT((a * *y - b).norm(), 1e-9 * b.norm()) << "seed " << seed;
      EXPECT_GE(y->minCoeff(), -1e-10) << "seed " << seed;
    }
    plain_total += plain, fast_total += fast;
  }
  EXPECT_LT(1.3 * (double)fast_total, (double)plain_total) << fast_total << " against " << plain_total;
}
