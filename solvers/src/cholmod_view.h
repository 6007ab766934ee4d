#ifndef CAIRN_SOLVERS_SRC_CHOLMOD_VIEW_H_
#define CAIRN_SOLVERS_SRC_CHOLMOD_VIEW_H_

#include <cstddef>
#include <string>

#include <cholmod.h>
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cairn/core/status.h"

namespace cairn::internal {

// A CHOLMOD view, without a copy, of an n x n symmetric matrix given by its lower triangle in
// compressed columns (CHOLMOD's stype -1): `column_starts` (n + 1 entries) and the sorted
// `rows` of each column, and `values`, or null for the pattern alone (CHOLMOD_PATTERN). The
// arrays must outlive the view.
inline cholmod_sparse LowerTriangleView(int n, size_t nonzeros, int* column_starts, int* rows,
                                        double* values) {
  cholmod_sparse view = {};
  view.nrow = view.ncol = static_cast<size_t>(n);
  view.nzmax = nonzeros;
  view.p = column_starts;
  view.i = rows;
  view.x = values;
  view.stype = -1;
  view.itype = CHOLMOD_INT;
  view.xtype = values != nullptr ? CHOLMOD_REAL : CHOLMOD_PATTERN;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

// The view of `lower`, a compressed lower triangle (Eigen keeps each column's rows sorted).
inline cholmod_sparse LowerTriangleView(Eigen::SparseMatrix<double>* lower) {
  return LowerTriangleView(static_cast<int>(lower->rows()), static_cast<size_t>(lower->nonZeros()),
                           lower->outerIndexPtr(), lower->innerIndexPtr(), lower->valuePtr());
}

// A CHOLMOD workspace and the factor analyzed in it, started and freed with it; failures come
// back as a Status, never on stdout.
struct CholmodFactor {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  CholmodFactor() {
    cholmod_start(&common);
    common.print = 0;
  }
  ~CholmodFactor() {
    Free();
    cholmod_finish(&common);
  }
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;
  void Free() {
    if (factor != nullptr) cholmod_free_factor(&factor, &common);
  }
  // X = A^-1 B with the factorized `factor`, one column per right-hand side.
  Status Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) {
    Eigen::MatrixXd rhs = b;  // column-major, as CHOLMOD's dense matrices
    cholmod_dense view = {};
    view.nrow = static_cast<size_t>(rhs.rows());
    view.ncol = static_cast<size_t>(rhs.cols());
    view.nzmax = view.nrow * view.ncol;
    view.d = view.nrow;
    view.x = rhs.data();
    view.xtype = CHOLMOD_REAL;
    view.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* solution = cholmod_solve(CHOLMOD_A, factor, &view, &common);
    if (solution == nullptr) {
      return Status::Internal("CHOLMOD: solve failed (status " + std::to_string(common.status) +
                              ")");
    }
    *x = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(solution->x), rhs.rows(),
                                           rhs.cols());
    cholmod_free_dense(&solution, &common);
    return Status::Ok();
  }
};

// CHOLMOD's choice between a simplicial and a supernodal factorization (CHOLMOD_AUTO): supernodal
// from this many flops per factor nonzero (CHOLMOD's default is 40). Measured on the pose graphs
// with Debian's ATLAS (one factorization of J^T J, 3x3 / 6x6 blocks, serial): simplicial wins
// at 10-83 (ais2klinik 6 ms vs 42 ms, city10000 34 vs 59), supernodal at 227 and 327 (sphere2500
// 63 vs 100 ms, torus3D 157 vs 309);
// docs/benchmarks.md, "The solver core's parts, measured".
constexpr double kSupernodalFlopsPerNonzero = 150.0;

// Sets `common` to factorize in the given order, choosing simplicial or supernodal by
// kSupernodalFlopsPerNonzero, always as LL' (so an indefinite matrix fails either way).
inline void UseGivenOrderLLt(cholmod_common* common) {
  common->nmethods = 1;
  common->method[0].ordering = CHOLMOD_GIVEN;
  common->postorder = 1;
  common->supernodal = CHOLMOD_AUTO;
  common->supernodal_switch = kSupernodalFlopsPerNonzero;
  common->final_ll = 1;
  common->quick_return_if_not_posdef = 1;
}

}  // namespace cairn::internal

#endif  // CAIRN_SOLVERS_SRC_CHOLMOD_VIEW_H_
