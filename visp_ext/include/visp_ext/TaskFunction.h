#pragma once
/*!
  \file TaskFunction.h
  The paper's task function (eq. 9–13) over a stack of ViSP features.

    e1  = W L⁺ (s − s_d)                                   (eq. 9)
    e   = W⁺ e1 + (I − W⁺W) g_s                            (eq. 11)
    T_c = −λ e − ∂ê/∂t                                     (eq. 12)
    ∂ê/∂t = W⁺ ∂ê1/∂t + (I − W⁺W) ∂g_s/∂t                  (eq. 13)

  L is the interaction matrix chosen by the interaction mode (at s_d as in the
  paper, current, or the mean of both); W is a full-rank matrix with
  Ker W = Ker L (eq. 10), by default W = L, so that e1 = s − s_d and
  W⁺ e1 = L⁺ (s − s_d): the law is then vpServo's DESIRED/PSEUDO_INVERSE one.
  Features are stacked by an internal vpServo (its feature list, error and
  interaction computations); the W algebra and the secondary term are ours.
*/

#include <optional>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/visual_features/vpBasicFeature.h>
#include <visp3/vs/vpAdaptiveGain.h>
#include <visp3/vs/vpServo.h>

namespace primservo {

enum class InteractionMode { Desired, Current, Mean };

/// The secondary cost's gradient and its time derivative (6-vectors, camera frame).
struct SecondaryTerms {
  vpColVector g_s = vpColVector(6, 0.0);      ///< g_s = (∂h_s/∂r)ᵀ
  vpColVector dg_s_dt = vpColVector(6, 0.0);  ///< ∂g_s/∂t
};

class TaskFunction {
 public:
  TaskFunction();

  /// Adds a current feature and its desired value; both must outlive the task.
  void addFeature(vpBasicFeature &s, vpBasicFeature &s_d,
                  unsigned int select = vpBasicFeature::FEATURE_ALL);
  void setLambda(double lambda);
  /// A gain that depends on the error (ViSP's vpAdaptiveGain): λ(‖e‖∞), high
  /// near convergence and low far from it, so that the first steps from a
  /// far-off start stay small (the trackers can follow) and the end is fast.
  void setAdaptiveGain(const vpAdaptiveGain &gain) { adaptive_ = gain; }
  /// The λ of eq. (12) for the task error e.
  double gainAt(const vpColVector &e) const { return adaptive_ ? adaptive_->value_const(e.infinityNorm()) : lambda_; }
  void setInteractionMode(InteractionMode mode);
  /// A user W (n × 6, full row rank, Ker W = Ker L at s_d, eq. 10). Checked by
  /// validateW(); without it W = L.
  void setW(const vpMatrix &W);

  unsigned int dimension();  ///< number of stacked features k

  /// Interaction matrix L (k × 6) of the chosen mode at the current features.
  vpMatrix interactionMatrix();
  /// Interaction matrix at s_d, whatever the mode (used for W's kernel and the linkage).
  vpMatrix desiredInteractionMatrix();

  /// Throws std::invalid_argument when a user W is not full row rank or has
  /// another kernel than L at s_d.
  void validateW();

  /// Computes T_c (eq. 12) from the current features, with optional secondary
  /// terms and an optional estimate of ∂e1/∂t (autonomous target motion).
  vpColVector computeControlLaw(const SecondaryTerms *secondary = nullptr,
                                const vpColVector *de1_dt = nullptr);

  /// The two halves of computeControlLaw(): e1 (eq. 9) from the current
  /// features, then T_c from it — so that ∂ê1/∂t can be estimated from e1 in between.
  const vpColVector &computeE1();
  vpColVector controlLaw(const SecondaryTerms *secondary = nullptr, const vpColVector *de1_dt = nullptr);

  /// The rate of e1 a camera velocity v causes on a motionless target,
  /// W L⁺ L v, with the matrices of the last computeE1().
  vpColVector e1RateFromCamera(const vpColVector &v) const;

  /// Projector I − W⁺W onto the motions the vision task leaves free, at s_d
  /// (constant for a user W; for W = L at s_d it is I − L⁺L).
  vpMatrix freeMotionProjector();

  // Results of the last computeControlLaw() call.
  const vpColVector &error() const { return error_; }  ///< s − s_d
  const vpColVector &e1() const { return e1_; }
  const vpColVector &e() const { return e_; }
  const vpMatrix &L() const { return L_; }
  const vpMatrix &W() const { return W_; }
  const vpMatrix &Wpinv() const { return Wpinv_; }
  const vpMatrix &projector() const { return projector_; }  ///< I − W⁺W
  unsigned int rank() const { return rank_; }

  /// Relative singular-value threshold of every pseudo-inverse here.
  static constexpr double kSingularThreshold = 1e-8;

 private:
  /// L (of the mode), L⁺, W, W⁺, I − W⁺W; kept while they cannot change (mode Desired).
  void computeMatrices();

  vpServo servo_;
  double lambda_ = 0.5;
  std::optional<vpAdaptiveGain> adaptive_;
  InteractionMode mode_ = InteractionMode::Desired;
  std::optional<vpMatrix> user_W_;

  vpColVector error_, e1_, e_;
  vpMatrix L_, Lpinv_, W_, Wpinv_, projector_;
  unsigned int rank_ = 0;
  bool matrices_valid_ = false;
};

}  // namespace primservo
