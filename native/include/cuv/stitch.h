#pragma once
// Step 2 (paper §4.2): the planar mesh whose per-triangle Jacobians are as
// close as possible to the step-1 rotations,
//   min 1/2 sum_t w_t sum_(i,j) cot(theta_t^k) |(u_j - u_i) - R_t (x_j - x_i)|^2
//       + sum_g W_g (alpha_g - 1)^2
//   subject to  u_j - u_i = alpha_g R_t (x_j - x_i) on every constrained edge,
//               u_p = pin_p.
// W_g starts at kScaleStiffness times the squared length of g's edges,
// and a line's edges share one alpha here (edge_rows.h: the repair frees
// them again).
// Without constraint rows that is L u = b for both coordinates (L the
// weighted cotangent Laplacian). With them the KKT system is solved by the
// augmented Lagrangian: (H + rho C^T C) x = f + C^T (rho d - lambda), with
// the factorisation kept, until C x = d to round-off. Without pins vertex 0
// is fixed at the origin (translation gauge).
//
// Performance: the matrix pattern (the mesh's vertex adjacency, once per
// block, merged with C^T C's) and CHOLMOD's symbolic analysis are made once
// per Stitcher; C^T C is formed once and rho is fixed at the first solve.
// Between solve() calls only the faces and scale unknowns whose weight
// changed are added into the matrix values and the right-hand side in
// place; then either a numeric refactorisation follows or, when few faces
// changed, CHOLMOD's low-rank update of the factorisation (each face's
// change is two rank-1 terms per block), by a fixed rule on the rank.
// The system of an island with a second thread is factorised in two
// halves side by side from kSplitFrom unknowns (split_cholesky.h), and
// then always refactorised. With rows, up to kSchurUpTo free vertices,
// the scale unknowns are eliminated instead (scale_schur.h): u and v share
// one factor, always refactorised too, and in two halves side by side
// from kSplitFrom free vertices a few re-weighting iterations in (analysed
// on the spare thread meanwhile, as the one-block system's split). The
// multipliers lambda carry over as the next solve's starting point.
//
// Accuracy::draft stops the multiplier iterations at kDraftTolerance
// instead of round-off: re-weighting only needs the signs of the UV areas
// of its intermediate solves, and each multiplier iteration gains about 3
// digits from a warm lambda (1e-7 -> 1e-10 -> 1e-13 on bunny00), so a draft
// is one or two solves instead of four or five. polish() then finishes the
// last draft to round-off on the same factorisation. Measured with the
// benchmark's constraint sets: multiplier solves 38 -> 22 (bunny00),
// 205 -> 83 (armadillo), the same iterations and flips on 6 real meshes;
// a draft tolerance of 1e-6 then saved a little more but changed
// armadillo's re-weighting path (38 -> 40 iterations). Since the repair is
// tried early with rows (injectivity.h), 1e-5 (one solve per draft) keeps
// the iterations and the flips on all 12 constrained real meshes of 10k
// faces or more, the distortion within 0.6%: multiplier solves 36 -> 23
// (armadillo), 29 -> 18 (diplodocus); step 2 + repair 5.68 -> 5.54 s.

#include <array>
#include <future>
#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include "cuv/linalg/scale_schur.h"
#include "cuv/linalg/sparse_cholesky.h"
#include "cuv/linalg/split_cholesky.h"
#include "cuv/local_frames.h"
#include "cuv/lower_constraints.h"
#include "cuv/types.h"

namespace cuv {

struct StitchResult {
  MatX2d uv;              // per island vertex
  Eigen::VectorXd alpha;  // per scale unknown
};

// The constraint rows' largest miss a draft solve accepts, relative to
// the island (whose bounding-box diagonal is 1, solve_island.cpp).
constexpr double kDraftTolerance = 1e-5;

// How hard the regularisation holds a scale multiplier at 1, against its
// edges' squared length (an edge's own energy is of that order, so the
// scales hold about as firmly as the mesh around them, at any
// resolution). It was a fixed W = 1 in the island's normalised units,
// where an edge's energy is about 1e-5 (man): every constrained edge kept
// its 3D length all but exactly, and the mesh around the chains folded
// instead. Each edge of a line its own free scale turned some of them
// back (alpha <= 0, 51 after man's first solve), which blocks the repair;
// one scale per line in step 2 does not. The 13 constrained benchmark
// meshes of 10k faces or more, CLI, medians of 3 interleaved: 4.83 ->
// 2.91 s (man 1.15 -> 0.46 s, 30 -> 9 re-weighting iterations; armadillo
// 0.85 -> 0.56; diplodocus 0.62 -> 0.34; lion 0.17 -> 0.08), all
// flip-free, and the isometric distortion lower on all 13 (man 2.68 ->
// 0.86, diplodocus 1.24 -> 0.51, lion 1.06 -> 0.71,
// cylinder_locally_refined 0.21 -> 0.045). In a run where 3 gave 3.44 s
// against 6.08: 2 gave 6.09 (mannequin-devil's repair 2.6 s), 5 gave 4.09.
constexpr double kScaleStiffness = 3.0;

// Where step 2's time goes, accumulated over a Stitcher's solves (seconds).
struct StitchStats {
  double setup = 0;     // constraint rows, pattern, C^T C (constructor)
  double assemble = 0;  // weight changes added into values and right-hand side
  int changed_faces = 0;       // faces re-assembled after the first solve, summed
  int multiplier_solves = 0;   // augmented-Lagrangian solves, summed over solve() calls
  int updated_solves = 0;      // solves after a low-rank update instead of a refactorisation
  int split_separator = 0;     // unknowns on the separator where factorised in halves, else 0
  CholeskyStats cholesky;
};

class Stitcher {
 public:
  // theta: per-face frame rotation from step 1 (empty: factorize_ahead and
  // set_rotations, without constraint rows). `constraints` may be null;
  // its pins are used only if use_pins. Keeps the CHOLMOD analysis across
  // solve() calls.
  // With constraint rows: through the scales' Schur complement where it
  // applies (kSchurUpTo, stitch.cpp), or the coupled matrix factorised whole
  // (in halves from kCoupledSplitFrom unknowns) as the tests compare.
  enum class CoupledSolve { schur_where_it_applies, whole };
  Stitcher(const TriMesh& mesh, const LocalFrames& frames, std::vector<double> theta,
           const IslandConstraints* constraints, bool use_pins,
           CoupledSolve coupled = CoupledSolve::schur_where_it_applies);

  enum class Accuracy { exact, draft };

  // face_weight: one per face (> 0); scale_weight: one per scale unknown.
  // Accuracy applies with constraint rows only (without, a solve is exact).
  StitchResult solve(const std::vector<double>& face_weight, const std::vector<double>& scale_weight,
                     Accuracy accuracy = Accuracy::exact);
  // Without constraint rows or pins the matrix does not depend on step 1's
  // rotations: factorise it for these weights ahead (on another thread
  // while step 1 runs; the Stitcher made with no theta), then
  // set_rotations(), and the first solve() with the same weights only
  // solves. The same sums in the same order as the usual way. With rows,
  // where the scales' Schur complement serves, its u-block factor (which
  // does not depend on theta either; the scale weights are
  // initial_scale_weights()), and the first solve adds W and S; elsewhere
  // the pattern's analysis alone (analyse_ahead).
  void factorize_ahead(const std::vector<double>& face_weight);
  // With constraint rows the matrix depends on step 1 (the rows' targets
  // turn with it) but its pattern does not (nor with pins): a Stitcher made
  // with any theta can analyse the pattern ahead (on another thread while
  // step 1 runs), then set_rotations() rebuilds the rows' values for the
  // real theta.
  void analyse_ahead();
  // Without rows, before the first factorisation: AMD's order of the
  // matrix's pattern, which its analysis then uses, as island vertices
  // (the gauge vertex left out). Step 1's matrix, the vertex graph's too,
  // can take it instead of ordering its own (StitchAhead::vertex_order).
  std::vector<int> order_by_vertices();
  // Step 1's rotations, after factorize_ahead or analyse_ahead and before
  // the first solve. False (the Stitcher unusable) if the rows' pattern came
  // out different, which it should not: the caller then makes a new one.
  // moved_pins: the constructor's constraints with the pins (on the same
  // vertices) moved, used from here on (solve_island fits the pins' scale
  // after step 1, the pattern analysed ahead meanwhile); must outlive this.
  bool set_rotations(std::vector<double> theta, const IslandConstraints* moved_pins = nullptr);

  // True when the last solve left the constraint rows at a draft's miss.
  bool needs_polish() const { return draft_; }
  // The last solve's weights to round-off: more multiplier iterations, no
  // refactorisation. Only after a solve.
  StitchResult polish();

  int scale_unknowns() const { return n_alpha_; }
  // Each scale's regularisation weight W to start from: kScaleStiffness
  // times the squared length of every edge it sizes (EdgeRows::sized).
  std::vector<double> initial_scale_weights() const;
  // True with constraint rows (or pins): u, v and the scales solved coupled.
  bool has_rows() const { return blocks_ == 2; }
  StitchStats stats() const;

 private:
  void build_constraint_rows(const IslandConstraints& constraints);
  void place_pins();  // fixed_uv_ from constraints_'s pins
  void build_pattern();
  // Ct_ from C_, and C^T C's lower triangle.
  Eigen::SparseMatrix<double> lower_ctc();
  // C^T C's values into ctc_values_ (its entries are in M_'s pattern).
  void fill_ctc_values(const Eigen::SparseMatrix<double>& CtC);
  // Adds delta times face f's energy terms to the matrix values and the rhs
  // (or to one of them).
  enum class Terms { all, matrix, rhs };
  void add_face(int f, double delta, Terms terms = Terms::all);
  // delta times face f's matrix terms as two rank-1 columns per block
  // (r r^T summed = the face's cotangent Laplacian); false if not PD.
  bool face_update_columns(int f, double delta, std::vector<Eigen::Triplet<double>>& columns,
                           int& next_column) const;
  // The scale weights' changes into H and the right-hand side (blocks_ ==
  // 2); with columns, each increase also as an update column (a decrease
  // clears *can_update). True if any changed.
  bool add_scale_weights(const std::vector<double>& scale_weight,
                         std::vector<Eigen::Triplet<double>>* columns = nullptr, int* rank = nullptr,
                         bool* can_update = nullptr);
  // rho large against H's diagonal: the multiplier converges in a few
  // solves. Fixed once (first solve or factorize_ahead), so that M changes
  // only by the weight changes.
  void fix_rho();
  void fill_values();  // M_'s values: H's plus rho times C^T C's (blocks_ == 2)
  // Refactorise, or update the factorisation by `columns` when their
  // number is small against the system's size (CHOLMOD's low-rank update;
  // a fixed rule, so the path taken does not depend on the machine).
  void refactor_or_update(const std::vector<Eigen::Triplet<double>>& columns, int rank, bool can_update);
  // Position of entry (row, col), row >= col, in the values array.
  int slot(int row, int col) const;
  // face_corner_ and face_slot_, once, before the first assembly (not in
  // the constructor: step 1 waits for the pattern's order, StitchAhead).
  void find_face_slots();
  // Multiplier iterations on the current factorisation until the rows
  // miss by less than `tolerance`; with check, throws InputError naming
  // the constraints that cannot all hold.
  StitchResult solve_multipliers(double tolerance, bool check);
  // The rows' miss a solve accepts: `relative` (1e-13 exact, kDraftTolerance
  // for a draft) of the island, scaled up with the pins' coordinates.
  double row_tolerance(double relative) const { return relative * (1 + d_.cwiseAbs().maxCoeff()); }
  StitchResult expand(const Eigen::VectorXd& u, const Eigen::VectorXd& v, Eigen::VectorXd alpha) const;

  const TriMesh& mesh_;
  const LocalFrames& frames_;
  const IslandConstraints* constraints_;
  std::vector<double> theta_;
  std::vector<int> free_index_;             // vertex -> unknown, -1 if fixed
  std::vector<int> free_vertex_;            // unknown -> vertex
  MatX2d fixed_uv_;                         // value of each fixed vertex
  bool pinned_ = false;                     // the pins fix vertices (else the gauge vertex 0)
  int n_free_ = 0, n_alpha_ = 0;
  int blocks_ = 1;                          // 1: one L for u and v; 2: [u; v; alpha] coupled by C
  Eigen::SparseMatrix<double> C_;           // rows over [u_free, v_free, alpha]
  Eigen::SparseMatrix<double> Ct_;          // C^T, kept
  Eigen::VectorXd d_;
  std::vector<int> row_owner_;
  std::vector<double> scale_sized_;  // per scale: EdgeRows::sized

  Eigen::SparseMatrix<double> M_;           // lower triangle, fixed pattern
  std::vector<std::array<int, 3>> face_corner_;  // each face's vertices, from face_halfedge(f, k)
  std::vector<int> face_slot_;              // per face, block, halfedge: 3 slots in M_ (find_face_slots)
  std::vector<double> h_values_;            // H's share of M_'s values (blocks_ == 2)
  std::vector<double> ctc_values_;          // C^T C's share of M_'s values (blocks_ == 2)
  Eigen::MatrixXd rhs_;                     // n_free x 2 (blocks 1) or n x 1 (blocks 2)
  std::vector<double> weight_;              // face weights now in the values
  std::vector<double> scale_weight_;        // scale weights now in the values
  Eigen::VectorXd lambda_;                  // multipliers of the last solve
  double rho_ = 0;                          // augmented-Lagrangian weight, fixed at the first solve
  bool draft_ = false;                      // the last solve stopped at kDraftTolerance
  bool rhs_pending_ = false;                // factorize_ahead left the rhs to the first solve
  // From kSplitFrom unknowns (the coupled system: kCoupledSplitFrom),
  // where the island has a second thread, the system is factorised in two
  // halves side by side (split_cholesky.h). The coupled one is analysed
  // for it at once; the one-block one, and the Schur complement's A, on
  // the spare thread from the first re-weighting iteration, which goes on
  // without waiting: the factorisations from a fixed later iteration take
  // it (kSplitTakenAt, stitch.cpp), so that the map does not depend on
  // when the analysis finished.
  static bool split_wanted(Eigen::Index rows, Eigen::Index from);
  bool split_ready();  // the coupled system's split analysed (on the first call) and usable
  // analyses a split of `pattern` on the spare thread, where split_wanted
  void start_split_analysis(const Eigen::SparseMatrix<double>& pattern, bool simplicial_sides);
  // the split into use at its re-weighting iteration (kSplitTakenAt), once
  // per factorisation from the one that starts its analysis
  void take_split_when_due();
  // Below that, the coupled system is solved through its scales' Schur
  // complement (scale_schur.h) where it has that block form, else whole.
  bool schur_ready();  // made (on the first call) and usable
  void factorize_system();  // in halves where split_, through schur_, else whole
  Eigen::MatrixXd solve_system(const Eigen::MatrixXd& b) const;

  SparseCholesky cholesky_;
  std::unique_ptr<SplitCholesky> split_;    // used instead of cholesky_ where it applies
  bool split_tried_ = false;
  bool a_split_tried_ = false;             // the Schur complement's A split aside (start_split_analysis)
  std::unique_ptr<ScaleSchur> schur_;       // likewise, for the coupled system below the split
  bool schur_tried_ = false;               // (set from the start with CoupledSolve::whole)
  bool schur_current_ = false;              // schur_ holds the last factorisation
  bool a_ahead_ = false;                    // factorize_ahead factorised schur_'s A alone
  std::future<std::unique_ptr<SplitCholesky>> split_analysis_;  // the one-block system's, or A's
  int split_due_in_ = 0;                    // factorisations before the one that takes it
  StitchStats stats_;
};

}  // namespace cuv
