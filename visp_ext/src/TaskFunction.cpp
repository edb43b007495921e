#include "visp_ext/TaskFunction.h"

#include <sstream>
#include <stdexcept>

namespace primservo {
namespace {

vpServo::vpServoIteractionMatrixType toVisp(InteractionMode mode) {
  switch (mode) {
    case InteractionMode::Current: return vpServo::CURRENT;
    case InteractionMode::Mean: return vpServo::MEAN;
    case InteractionMode::Desired: break;
  }
  return vpServo::DESIRED;
}

vpMatrix identity6() {
  vpMatrix I(6, 6);
  I.eye();
  return I;
}

}  // namespace

TaskFunction::TaskFunction() {
  // setServo() rather than the vpServo(type) constructor: the latter leaves the
  // pseudo-inverse threshold uninitialised in ViSP 3.5.0.
  servo_.setServo(vpServo::EYEINHAND_CAMERA);
  servo_.setInteractionMatrixType(vpServo::DESIRED, vpServo::PSEUDO_INVERSE);
  servo_.setForceInteractionMatrixComputation(true);
}

void TaskFunction::addFeature(vpBasicFeature &s, vpBasicFeature &s_d, unsigned int select) {
  servo_.addFeature(s, s_d, select);
  matrices_valid_ = false;
}

void TaskFunction::setLambda(double lambda) { lambda_ = lambda; }

void TaskFunction::setInteractionMode(InteractionMode mode) {
  mode_ = mode;
  matrices_valid_ = false;
}

void TaskFunction::setW(const vpMatrix &W) {
  user_W_ = W;
  matrices_valid_ = false;
}

unsigned int TaskFunction::dimension() { return servo_.getDimension(); }

vpMatrix TaskFunction::interactionMatrix() {
  servo_.setInteractionMatrixType(toVisp(mode_), vpServo::PSEUDO_INVERSE);
  return servo_.computeInteractionMatrix();
}

vpMatrix TaskFunction::desiredInteractionMatrix() {
  servo_.setInteractionMatrixType(vpServo::DESIRED, vpServo::PSEUDO_INVERSE);
  vpMatrix L_d = servo_.computeInteractionMatrix();
  servo_.setInteractionMatrixType(toVisp(mode_), vpServo::PSEUDO_INVERSE);
  return L_d;
}

void TaskFunction::validateW() {
  if (!user_W_) return;
  const vpMatrix &W = *user_W_;
  if (W.getCols() != 6) {
    std::ostringstream msg;
    msg << "W must have 6 columns (one per camera d.o.f.), got " << W.getCols();
    throw std::invalid_argument(msg.str());
  }
  vpMatrix Wpinv;
  const unsigned int rank_W = W.pseudoInverse(Wpinv, kSingularThreshold);
  if (rank_W != W.getRows()) {
    std::ostringstream msg;
    msg << "W must be full rank: " << W.getRows() << " rows but rank " << rank_W;
    throw std::invalid_argument(msg.str());
  }
  // Ker W = Ker L (eq. 10) ⇔ both have the same row-space projector.
  const vpMatrix L_d = desiredInteractionMatrix();
  const vpMatrix P_W = Wpinv * W;
  vpMatrix L_d_pinv;
  const unsigned int rank_L = L_d.pseudoInverse(L_d_pinv, kSingularThreshold);
  const vpMatrix P_L = L_d_pinv * L_d;
  const double gap = (P_W - P_L).frobeniusNorm();
  if (gap > 1e-6) {
    std::ostringstream msg;
    msg << "Ker W differs from Ker L at s_d (eq. 10): the projectors differ by " << gap
        << " (Frobenius); W needs rank " << rank_L << " and the same kernel as L";
    throw std::invalid_argument(msg.str());
  }
}

void TaskFunction::computeMatrices() {
  L_ = interactionMatrix();
  const unsigned int rank_L = L_.pseudoInverse(Lpinv_, kSingularThreshold);
  if (user_W_) {
    W_ = *user_W_;
    rank_ = W_.pseudoInverse(Wpinv_, kSingularThreshold);
  } else {  // W = L: its pseudo-inverse is already there
    W_ = L_;
    Wpinv_ = Lpinv_;
    rank_ = rank_L;
  }
  projector_ = identity6() - Wpinv_ * W_;
  // L at s_d (the paper's choice) does not change from one iteration to the next.
  matrices_valid_ = mode_ == InteractionMode::Desired;
}

vpMatrix TaskFunction::freeMotionProjector() {
  const vpMatrix W = user_W_ ? *user_W_ : desiredInteractionMatrix();
  return identity6() - W.pseudoInverse(kSingularThreshold) * W;
}

const vpColVector &TaskFunction::computeE1() {
  if (!matrices_valid_) computeMatrices();
  error_ = servo_.computeError();
  e1_ = W_ * (Lpinv_ * error_);  // eq. (9)
  return e1_;
}

vpColVector TaskFunction::e1RateFromCamera(const vpColVector &v) const {
  // ė1 = W L⁺ ṡ with ṡ = L T_c (eq. 3) for a motionless target.
  return W_ * (Lpinv_ * (L_ * v));
}

vpColVector TaskFunction::computeControlLaw(const SecondaryTerms *secondary,
                                            const vpColVector *de1_dt) {
  computeE1();
  return controlLaw(secondary, de1_dt);
}

vpColVector TaskFunction::controlLaw(const SecondaryTerms *secondary, const vpColVector *de1_dt) {
  e_ = Wpinv_ * e1_;              // eq. (11), vision part
  vpColVector de_dt(6, 0.0);      // eq. (13)
  if (de1_dt) de_dt += Wpinv_ * (*de1_dt);
  if (secondary) {
    e_ += projector_ * secondary->g_s;
    de_dt += projector_ * secondary->dg_s_dt;
  }
  return -gainAt(e_) * e_ - de_dt;  // eq. (12)
}

}  // namespace primservo
