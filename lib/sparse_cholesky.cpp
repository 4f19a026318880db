#include "sparse_cholesky.hpp"

#include <cholmod.h>

#include "errors.hpp"

namespace sj {

struct SparseCholesky::Factor {
  cholmod_common common;
  cholmod_factor* l = nullptr;
  // cholmod_solve2's workspace, kept between solves (a solve allocates nothing after the first).
  cholmod_dense *x = nullptr, *y = nullptr, *e = nullptr;
  Factor() {
    cholmod_start(&common);
    common.print = 0;  // no messages on stdout / stderr: the caller reports
    common.error_handler = nullptr;
  }
  void clear() {
    if (l) cholmod_free_factor(&l, &common);
    for (cholmod_dense** d : {&x, &y, &e})
      if (*d) cholmod_free_dense(d, &common);
  }
  ~Factor() {
    clear();
    cholmod_finish(&common);
  }
};

SparseCholesky::SparseCholesky() : f_(new Factor) {}
SparseCholesky::~SparseCholesky() = default;

bool SparseCholesky::compute(const Eigen::SparseMatrix<double>& m) {
  f_->clear();
  if (m.rows() != m.cols()) throw InternalError("sparse Cholesky: the matrix must be square");
  Eigen::SparseMatrix<double> lower = m.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  // A view of Eigen's compressed columns as CHOLMOD's (int indices, sorted, packed, the lower
  // triangle of a symmetric matrix: stype -1).
  cholmod_sparse a{};
  a.nrow = a.ncol = (size_t)lower.rows();
  a.nzmax = (size_t)lower.nonZeros();
  a.p = lower.outerIndexPtr();
  a.i = lower.innerIndexPtr();
  a.x = lower.valuePtr();
  a.stype = -1;
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  Factor& f = *f_;
  f.common.supernodal = CHOLMOD_SUPERNODAL;  // the factorisation in dense blocks
  f.l = cholmod_analyze(&a, &f.common);      // fill-reducing ordering: the best of AMD and METIS
  if (!f.l) return false;
  if (!cholmod_factorize(&a, f.l, &f.common) || f.common.status != CHOLMOD_OK || f.l->minor < f.l->n) {
    f.clear();
    return false;
  }
  // Simplicial L L^T for the solves: 1.4x faster than the supernodal solve with the reference BLAS.
  if (!cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, f.l, &f.common)) {
    f.clear();
    return false;
  }
  return true;
}

bool SparseCholesky::factorised() const { return f_->l != nullptr; }

long SparseCholesky::factor_nonzeros() const {
  if (!f_->l) return 0;
  const int* p = static_cast<const int*>(f_->l->p);
  return p ? (long)p[f_->l->n] : 0;
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  Factor& f = *f_;
  if (!f.l) throw InternalError("sparse Cholesky: solve without a factorisation");
  if ((size_t)b.size() != f.l->n) throw InternalError("sparse Cholesky: the right-hand side has the wrong size");
  cholmod_dense rhs{};
  rhs.nrow = rhs.nzmax = rhs.d = (size_t)b.size();
  rhs.ncol = 1;
  rhs.x = const_cast<double*>(b.data());  // read only
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  if (!cholmod_solve2(CHOLMOD_A, f.l, &rhs, nullptr, &f.x, nullptr, &f.y, &f.e, &f.common))
    throw InternalError("sparse Cholesky: the solve failed");
  return Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(f.x->x), b.size());
}

}  // namespace sj
