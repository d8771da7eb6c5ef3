// The Pinocchio peer: a planar revolute chain (joints about z, link k along the x axis of
// joint k) built with Pinocchio's own model API, and the two calls a C++ or Python user
// would make instead of ours. Compiled by benches/peer/pinocchio.rs with -O3
// -march=native -DNDEBUG, header-only (no explicit instantiation from the wheel's
// library), so the peer is built for this CPU as our code is.
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics-derivatives.hpp>

namespace pin = pinocchio;

struct PinArm {
  pin::Model model;
  pin::Data data;
  pin::FrameIndex tip;
  pin::Data::Matrix6x J;
  pin::Tensor<double, 3> H;
};

extern "C" {

// n revolute joints; a[k] is the length of link k (the tip is a[n-1] past joint n).
PinArm *pin_arm_new(int n, const double *a) {
  pin::Model model;
  pin::JointIndex parent = 0;
  for (int k = 0; k < n; ++k) {
    pin::SE3 place = pin::SE3::Identity();
    if (k > 0) place.translation() << a[k - 1], 0.0, 0.0;
    parent = model.addJoint(parent, pin::JointModelRZ(), place, "joint" + std::to_string(k));
  }
  pin::SE3 tip = pin::SE3::Identity();
  tip.translation() << a[n - 1], 0.0, 0.0;
  pin::FrameIndex id = model.addFrame(pin::Frame("tip", parent, tip, pin::OP_FRAME));
  PinArm *arm = new PinArm{model, pin::Data(model), id, pin::Data::Matrix6x::Zero(6, n),
                           pin::Tensor<double, 3>(6, n, n)};
  arm->H.setZero();
  return arm;
}

void pin_arm_free(PinArm *arm) { delete arm; }

// (a): the tip's 6×n Jacobian, LOCAL_WORLD_ALIGNED (rows x, y, z, ωx, ωy, ωz).
void pin_jacobian(PinArm *arm, const double *q) {
  Eigen::Map<const Eigen::VectorXd> qv(q, arm->model.nq);
  pin::computeFrameJacobian(arm->model, arm->data, qv, arm->tip, pin::LOCAL_WORLD_ALIGNED,
                            arm->J);
}

// (b): the Jacobian and the kinematic Hessian of the tip, LOCAL_WORLD_ALIGNED.
void pin_jacobian_hessian(PinArm *arm, const double *q) {
  Eigen::Map<const Eigen::VectorXd> qv(q, arm->model.nq);
  pin::computeJointJacobians(arm->model, arm->data, qv);
  pin::computeJointKinematicHessians(arm->model, arm->data);
  pin::getFrameJacobian(arm->model, arm->data, arm->tip, pin::LOCAL_WORLD_ALIGNED, arm->J);
  pin::getFrameKinematicHessian(arm->model, arm->data, arm->tip, pin::LOCAL_WORLD_ALIGNED,
                                arm->H);
}

// The last results, for the agreement check: J column-major (6×n), H[i, j, k] at
// i + 6 (j + n k), Eigen's tensor layout.
const double *pin_arm_jacobian(const PinArm *arm) { return arm->J.data(); }
const double *pin_arm_hessian(const PinArm *arm) { return arm->H.data(); }
}
