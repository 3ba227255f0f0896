#include "cuv/linalg/sparse_cholesky.h"

#include <chrono>
#include <vector>

#include <cholmod.h>

#include "cuv/cancel.h"
#include "cuv/linalg/checks.h"

namespace cuv {
namespace {

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Bytes the numeric factorisation will allocate, known from the symbolic
// analysis: the factor's values and indices, and the supernodal update
// workspace.
double factor_bytes(const cholmod_factor* L, const cholmod_common* cc) {
  if (L->is_super)
    return 8.0 * double(L->xsize) + sizeof(int) * double(L->ssize) + 8.0 * double(L->maxcsize);
  return (8.0 + sizeof(int)) * cc->lnz;
}

// "step 2", "step 1 of island 3 (...)" -> "its step 2 factorisation"
std::string factorisation_name(const std::string& what) {
  return "its " + what.substr(0, what.find(" of ")) + " factorisation";
}

// CHOLMOD's view of a compressed Eigen matrix (no copy).
cholmod_sparse view(const Eigen::SparseMatrix<double>& A, int stype) {
  cholmod_sparse s{};
  s.nrow = static_cast<size_t>(A.rows());
  s.ncol = static_cast<size_t>(A.cols());
  s.nzmax = static_cast<size_t>(A.nonZeros());
  s.p = const_cast<int*>(A.outerIndexPtr());
  s.i = const_cast<int*>(A.innerIndexPtr());
  s.x = const_cast<double*>(A.valuePtr());
  s.nz = nullptr;
  s.z = nullptr;
  s.stype = stype;
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

}  // namespace

struct SparseCholesky::Impl {
  cholmod_common cc;
  cholmod_factor* L = nullptr;        // from cholmod_factorize (supernodal)
  cholmod_factor* updated = nullptr;  // L with updates applied (simplicial LDL'), if any
  std::vector<int> inverse_perm;      // original row -> row of L
  const cholmod_factor* current() const { return updated ? updated : L; }
  Impl() {
    cholmod_start(&cc);
    // CHOLMOD's own choice: supernodal (dense BLAS on the supernodes) where
    // the factor is dense enough to pay for it, else simplicial. The local
    // repair factorises many patches of a few hundred to a few thousand
    // unknowns, where supernodes are tiny and every BLAS call takes
    // OpenBLAS's allocation lock (contended by the repair's two threads).
    // Against always supernodal, CLI best of 3: repair 0.170 -> 0.103 s on
    // bunny00, 0.106 -> 0.064 s on armadillo; constrained lion-head 0.078
    // -> 0.035 s, bear 0.134 -> 0.090 s; steps 1 and 2 unchanged.
    cc.supernodal = CHOLMOD_AUTO;
    cc.final_ll = 1;  // a simplicial factor as LL^T too: LDL^T would accept an indefinite matrix
    cc.final_asis = 1;                   // keep L as CHOLMOD computed it
    cc.print = 0;                        // failures come back as exceptions, not stderr
    // AMD only. CHOLMOD's default also tries METIS when AMD's fill is
    // high, which it is on every mesh past ~100k vertices: METIS saves about
    // 40% of the factorisation's flops there but its analysis costs about
    // 3 s at 1M triangles (14 s on step 2's coupled [u; v; alpha] system),
    // more than it saves for the one to a few factorisations of an unwrap.
    cc.nmethods = 1;
    cc.method[0].ordering = CHOLMOD_AMD;
    cc.postorder = 1;
  }
  ~Impl() {
    cholmod_free_factor(&updated, &cc);
    cholmod_free_factor(&L, &cc);
    cholmod_finish(&cc);
  }
};

SparseCholesky::SparseCholesky(std::string what, Kind kind)
    : impl_(std::make_unique<Impl>()), what_(std::move(what)), kind_(kind) {}

SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  if (!try_factorize(A))
    throw SolverError(what_ + ": CHOLMOD could not factorise the matrix (status " +
                      std::to_string(CHOLMOD_NOT_POSDEF) + ", not positive definite)");
}

void SparseCholesky::analyse(const Eigen::SparseMatrix<double>& A) {
  if (impl_->L) return;
  if (!A.isCompressed()) {
    Eigen::SparseMatrix<double> copy = A;
    copy.makeCompressed();
    analyse(copy);
    return;
  }
  cholmod_sparse s = view(A, kind_ == Kind::Symmetric ? -1 : 0);
  cholmod_common* cc = &impl_->cc;
  // Below kRelaxedBelow rows, supernodes amalgamated 3x as far as CHOLMOD's
  // default (4, 16, 48 columns): a few more zeros stored, fewer and larger
  // BLAS calls. CLI best of 3 interleaved: the coupled step-2
  // factorisations with the constraint sets 12-20% faster (diplodocus 0.60
  // -> 0.47 s, bunny00 0.38 -> 0.31 s, lion 0.133 -> 0.110 s), step 1
  // 10-20%, the 300k grid's solve 0.77 -> 0.72 s for 383 -> 469 MB. At 1M
  // triangles (500k rows and more) it was no faster and took 270 MB more.
  constexpr Eigen::Index kRelaxedBelow = 400000;
  const bool relaxed = A.rows() < kRelaxedBelow;
  cc->nrelax[0] = relaxed ? 12 : 4;
  cc->nrelax[1] = relaxed ? 48 : 16;
  cc->nrelax[2] = relaxed ? 144 : 48;
  const auto start = std::chrono::steady_clock::now();
  impl_->L = cholmod_analyze(&s, cc);
  stats_.analyse += since(start);
  if (!impl_->L || cc->status < CHOLMOD_OK)
    throw SolverError(what_ + ": CHOLMOD's symbolic analysis failed (status " +
                      std::to_string(cc->status) + ")");
  stats_.estimated_bytes = factor_bytes(impl_->L, cc);
  check_memory(stats_.estimated_bytes, factorisation_name(what_));
}

bool SparseCholesky::try_factorize(const Eigen::SparseMatrix<double>& A) {
  check_finite(A, what_ + " matrix");
  Eigen::SparseMatrix<double> copy;
  const Eigen::SparseMatrix<double>* M = &A;
  if (!A.isCompressed()) {
    copy = A;
    copy.makeCompressed();
    M = &copy;
  }
  cholmod_sparse s = view(*M, kind_ == Kind::Symmetric ? -1 : 0);
  cholmod_common* cc = &impl_->cc;
  analyse(*M);
  poll_cancel();
  cholmod_free_factor(&impl_->updated, cc);  // a refactorisation supersedes the updates
  const auto start = std::chrono::steady_clock::now();
  const int ok = cholmod_factorize(&s, impl_->L, cc);
  stats_.last_factorize = since(start);
  stats_.factorize += stats_.last_factorize;
  ++stats_.factorizations;
  if (cc->status == CHOLMOD_NOT_POSDEF || impl_->L->minor < impl_->L->n) return false;
  if (!ok || cc->status < CHOLMOD_OK)
    throw SolverError(what_ + ": CHOLMOD could not factorise the matrix (status " +
                      std::to_string(cc->status) + ")");
  stats_.factor_nonzeros = cc->lnz;
  return true;
}

double SparseCholesky::rcond() const {
  if (!impl_->L) return 0;
  return cholmod_rcond(const_cast<cholmod_factor*>(impl_->current()), &impl_->cc);
}

bool SparseCholesky::update(const Eigen::SparseMatrix<double>& U) {
  cholmod_common* cc = &impl_->cc;
  if (!impl_->L || static_cast<size_t>(U.rows()) != impl_->L->n)
    throw SolverError(what_ + ": update without a matching factorisation");
  if (U.cols() == 0) return true;
  poll_cancel();  // re-weighting iterations that update instead of refactorising
  check_finite(U, what_ + " update");
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(impl_->L->n);
  if (impl_->inverse_perm.empty()) {
    impl_->inverse_perm.resize(n);
    const int* perm = static_cast<const int*>(impl_->L->Perm);
    for (int k = 0; k < n; ++k) impl_->inverse_perm[perm[k]] = k;
  }
  // CHOLMOD's update works in L's row order: U's rows permuted, sorted per column.
  Eigen::SparseMatrix<double> P(U.rows(), U.cols());
  {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<size_t>(U.nonZeros()));
    for (int c = 0; c < U.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(U, c); it; ++it)
        t.emplace_back(impl_->inverse_perm[it.row()], c, it.value());
    P.setFromTriplets(t.begin(), t.end());
    P.makeCompressed();
  }
  cholmod_sparse u = view(P, 0);
  if (!impl_->updated) {
    impl_->updated = cholmod_copy_factor(impl_->L, cc);
    if (!impl_->updated) return false;
  }
  const int ok = cholmod_updown(1, &u, impl_->updated, cc);
  stats_.update += since(start);
  if (!ok || cc->status < CHOLMOD_OK || impl_->updated->minor < impl_->updated->n) {
    cholmod_free_factor(&impl_->updated, cc);
    return false;
  }
  ++stats_.updates;
  stats_.update_rank += static_cast<int>(U.cols());
  return true;
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& rhs) const {
  check_finite(rhs, what_ + " right-hand side");
  if (!impl_->L || static_cast<size_t>(rhs.rows()) != impl_->L->n)
    throw SolverError(what_ + ": solve without a matching factorisation");
  const auto start = std::chrono::steady_clock::now();
  cholmod_dense b{};
  b.nrow = static_cast<size_t>(rhs.rows());
  b.ncol = static_cast<size_t>(rhs.cols());
  b.nzmax = b.nrow * b.ncol;
  b.d = b.nrow;
  b.x = const_cast<double*>(rhs.data());
  b.z = nullptr;
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, const_cast<cholmod_factor*>(impl_->current()), &b,
                                   &impl_->cc);
  if (!x) throw SolverError(what_ + ": CHOLMOD's solve failed");
  Eigen::MatrixXd out =
      Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x), rhs.rows(), rhs.cols());
  cholmod_free_dense(&x, &impl_->cc);
  stats_.solve += since(start);
  ++stats_.solves;
  check_finite(out, what_ + " solution");
  return out;
}

}  // namespace cuv
