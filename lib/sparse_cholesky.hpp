// The sparse Cholesky factorisation behind the force witness (lib/force_witness): M = L L^T of
// a symmetric positive definite matrix, by CHOLMOD (SuiteSparse, libsuitesparse-dev), whose
// headers stay in sparse_cholesky.cpp.
//
// Why CHOLMOD and not Eigen's SimplicialLDLT: on A A^T of an N = 2000 steady state (0.61, 5,203
// contacts, 11,868 rows, 297,216 non-zeros) Eigen's AMD ordering leaves 6.2 million non-zeros
// in L, factorised in 4.4 s and solved in 11.5 ms; CHOLMOD picks METIS's nested dissection (4.35
// million), factorises supernodally in 1.0 s (dense blocks) and, converted to a simplicial
// factor, solves in 5.3 ms (bench/RESULTS.md, session 25). The witness makes one factorisation
// per network and two to ten solves per Douglas-Rachford round.
#pragma once
#include <Eigen/SparseCore>
#include <memory>

namespace sj {

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // Factorises m (square, symmetric; its lower triangle is read). False, and nothing to solve
  // with, when m is not numerically positive definite.
  bool compute(const Eigen::SparseMatrix<double>& m);
  bool factorised() const;
  // x = M^-1 b.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  long factor_nonzeros() const;  // of L, the diagonal included

 private:
  struct Factor;  // CHOLMOD lives here
  std::unique_ptr<Factor> f_;
};

}  // namespace sj
