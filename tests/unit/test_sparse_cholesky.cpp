// lib/sparse_cholesky (CHOLMOD behind the force witness): solves against Eigen's dense LLT on a
// sparse symmetric positive definite matrix with the structure of a contact network's A A^T
// (a periodic ring of 3 x 3 blocks), refuses an indefinite matrix, and keeps its workspace
// between solves of different right-hand sides.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "sparse_cholesky.hpp"

using namespace sj;

namespace {
// A "stiffness" of a ring of n nodes, 3 components each, with random 3 x 3 bonds b b^T, plus a
// shift: symmetric positive definite, sparse (a node couples to its two neighbours and one
// node across the ring), its condition set by the shift.
Eigen::SparseMatrix<double> ring_matrix(int n, double shift, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  auto bond = [&](int i, int j) {
    Eigen::Matrix3d b;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) b(r, c) = g(rng);
    const Eigen::Matrix3d k = b * b.transpose();
    dense.block(3 * i, 3 * i, 3, 3) += k, dense.block(3 * j, 3 * j, 3, 3) += k;
    dense.block(3 * i, 3 * j, 3, 3) -= k, dense.block(3 * j, 3 * i, 3, 3) -= k;
  };
  for (int i = 0; i < n; ++i) bond(i, (i + 1) % n), bond(i, (i + n / 2) % n);
  dense += shift * Eigen::MatrixXd::Identity(3 * n, 3 * n);
  return dense.sparseView();
}
}  // namespace

TEST(SparseCholesky, SolvesAsTheDenseFactorisationDoes) {
  const Eigen::SparseMatrix<double> m = ring_matrix(200, 1e-6, 7);
  SparseCholesky chol;
  ASSERT_TRUE(chol.compute(m));
  EXPECT_TRUE(chol.factorised());
  EXPECT_GE(chol.factor_nonzeros(), m.rows());  // at least the diagonal
  const Eigen::MatrixXd dense(m);
  const Eigen::LLT<Eigen::MatrixXd> reference(dense);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 3; ++trial) {  // the reused workspace: three right-hand sides
    Eigen::VectorXd b(m.rows());
    for (Eigen::Index r = 0; r < b.size(); ++r) b[r] = g(rng);
    const Eigen::VectorXd x = chol.solve(b), y = reference.solve(b);
    EXPECT_LT((x - y).norm(), 1e-8 * y.norm()) << "trial " << trial;
    // backward stable: the residual a rounding error of |M| |x| (the condition number is ~1e8)
    EXPECT_LT((m * x - b).norm(), 1e-13 * m.norm() * x.norm()) << "trial " << trial;
  }
}

TEST(SparseCholesky, RefusesAnIndefiniteMatrix) {
  Eigen::SparseMatrix<double> m = ring_matrix(20, 0, 5);  // a null space: the ring's translations
  for (int r = 0; r < 3; ++r) m.coeffRef(r, r) -= 1.0;    // and now a negative direction
  SparseCholesky chol;
  EXPECT_FALSE(chol.compute(m));
  EXPECT_FALSE(chol.factorised());
  EXPECT_THROW(chol.solve(Eigen::VectorXd::Ones(m.rows())), std::exception);
}
