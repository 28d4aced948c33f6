// Pinocchio timings of the five algorithms of `cargo bench -p manip-dynamics
// --bench dynamics`, and of the two Panda control periods of `cargo bench -p
// manip-control --bench control`, on the same Panda (Franka's inertials, the joint frames of
// crates/models/urdf/panda.urdf) and the same state. Median of 51 batches.
//
// Build (Pinocchio 4.1 from `pip install pin cmeel-eigen`, P = its cmeel.prefix):
//   g++ -O3 -march=native -DNDEBUG -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS \
//     -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
//     -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -std=c++17 pinocchio_bench.cpp \
//     -I$P/include -I$P/include/eigen3 -L$P/lib -lpinocchio_default \
//     -Wl,-rpath,$P/lib -o pinocchio_bench
// With -DWITH_COAL -DPINOCCHIO_WITH_COLLISION -lpinocchio_collision -lcoal it
// also times coal's distances between the Panda's collision capsules
// (crates/models/urdf/panda.urdf, the pairs of crates/models/srdf/panda.srdf)
// as `cargo bench -p manip-kinematics --bench kinematics` does.
#ifdef WITH_COAL
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/geometry.hpp>
#include <pinocchio/collision/distance.hpp>
#include <coal/shape/geometric_shapes.h>
#endif
#include <pinocchio/multibody.hpp>
#include <pinocchio/math.hpp>

#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <chrono>
#include <cstdio>
#include <algorithm>
#include <vector>
using namespace pinocchio;
template <class F> double median_ns(F f) {
  std::vector<double> samples;
  for (int s = 0; s < 51; ++s) {
    const int iters = 20000;
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < iters; ++i) f();
    auto t1 = std::chrono::steady_clock::now();
    samples.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / iters);
  }
  std::sort(samples.begin(), samples.end());
  return samples[samples.size() / 2];
}
int main() {
  Model model; JointIndex parent = 0;
  { Eigen::Vector3d r(0,0,0); Eigen::Vector3d p(0,0,0.333);
    SE3 place(rpy::rpyToMatrix(r), p); parent = model.addJoint(parent, JointModelRZ(), place, "j1");
    Eigen::Matrix3d I; I << 0.70337,-0.000139,0.006772,-0.000139,0.70661,0.019169,0.006772,0.019169,0.009117;
    model.appendBodyToJoint(parent, Inertia(4.970684, Eigen::Vector3d(3.875e-03,2.081e-03,-0.1750), I), SE3::Identity()); }
  { Eigen::Vector3d r(-1.5707963267948966,0,0); Eigen::Vector3d p(0,0,0);
    SE3 place(rpy::rpyToMatrix(r), p); parent = model.addJoint(parent, JointModelRZ(), place, "j2");
    Eigen::Matrix3d I; I << 0.007962,-0.003925,0.010254,-0.003925,0.02811,0.000704,0.010254,0.000704,0.025995;
    model.appendBodyToJoint(parent, Inertia(0.646926, Eigen::Vector3d(-3.141e-03,-2.872e-02,3.495e-03), I), SE3::Identity()); }
  { Eigen::Vector3d r(1.5707963267948966,0,0); Eigen::Vector3d p(0,-0.316,0);
    SE3 place(rpy::rpyToMatrix(r), p); parent = model.addJoint(parent, JointModelRZ(), place, "j3");
    Eigen::Matrix3d I; I << 0.037242,-0.004761,-0.011396,-0.004761,0.036155,-0.012805,-0.011396,-0.012805,0.01083;
    model.appendBodyToJoint(parent, Inertia(3.228604, Eigen::Vector3d(2.7518e-02,3.9252e-02,-6.6502e-02), I), SE3::Identity()); }
  { Eigen::Vector3d r(1.5707963267948966,0,0); Eigen::Vector3d p(0.0825,0,0);
    SE3 place(rpy::rpyToMatrix(r), p); parent = model.addJoint(parent, JointModelRZ(), place, "j4");
    Eigen::Matrix3d I; I << 0.025853,0.007796,-0.001332,0.007796,0.019552,0.008641,-0.001332,0.008641,0.028323;
    model.appendBodyToJoint(parent, Inertia(3.587895, Eigen::Vector3d(-5.317e-02,1.04419e-01,2.7454e-02), I), SE3::Identity()); }
  { Eigen::Vector3d r(-1.5707963267948966,0,0); Eigen::Vector3d p(-0.0825,0.384,0);
    SE3 place(rpy::rpyToMatrix(r), p); parent = model.addJoint(parent, JointModelRZ(), place, "j5");
    Eigen::Matrix3d I; I << 0.035549,-0.002117,-0.004037,-0.002117,0.029474,0.000229,-0.004037,0.000229,0.008627;
    model.appendBodyToJoint(parent, Inertia(1.225946, Eigen::Vector3d(-1.1953e-02,4.1065e-02,-3.8437e-02), I), SE3::Identity()); }
  { Eigen::Vector3d r(1.5707963267948966,0,0); Eigen::Vector3d p(0,0,0);
    SE3 place(rpy::rpyToMatrix(r), p); parent = model.addJoint(parent, JointModelRZ(), place, "j6");
    Eigen::Matrix3d I; I << 0.001964,0.000109,-0.001158,0.000109,0.004354,0.000341,-0.001158,0.000341,0.005433;
    model.appendBodyToJoint(parent, Inertia(1.666555, Eigen::Vector3d(6.0149e-02,-1.4117e-02,-1.0517e-02), I), SE3::Identity()); }
  { Eigen::Vector3d r(1.5707963267948966,0,0); Eigen::Vector3d p(0.088,0,0);
    SE3 place(rpy::rpyToMatrix(r), p); parent = model.addJoint(parent, JointModelRZ(), place, "j7");
    Eigen::Matrix3d I; I << 0.012516,-0.000428,-0.001196,-0.000428,0.010027,-0.000741,-0.001196,-0.000741,0.004815;
    model.appendBodyToJoint(parent, Inertia(0.735522, Eigen::Vector3d(1.0517e-02,-4.252e-03,6.1597e-02), I), SE3::Identity()); }

  Data data(model);
  Eigen::VectorXd q(7), v(7), a(7);
  q << 0.3, -0.5, 0.4, -1.9, 0.2, 1.6, 0.7;
  v << 0.8, -0.6, 0.5, 0.9, -1.2, 0.7, 1.5;
  a << 1.1, 0.4, -0.7, 0.3, 2.0, -1.5, 0.6;
  Eigen::VectorXd tau = rnea(model, data, q, v, a);
  printf("panda/crba %.1f ns\n", median_ns([&] { crba(model, data, q); asm volatile("" ::: "memory"); }));
  printf("panda/rnea %.1f ns\n", median_ns([&] { rnea(model, data, q, v, a); asm volatile("" ::: "memory"); }));
  printf("panda/coriolis %.1f ns\n", median_ns([&] { computeCoriolisMatrix(model, data, q, v); asm volatile("" ::: "memory"); }));
  printf("panda/gravity %.1f ns\n", median_ns([&] { computeGeneralizedGravity(model, data, q); asm volatile("" ::: "memory"); }));
  printf("panda/aba %.1f ns\n", median_ns([&] { aba(model, data, q, v, tau); asm volatile("" ::: "memory"); }));

  // One sampled control period as `cargo bench -p manip-control --bench
  // control` times it: the law, then one classical RK4 step of the ABA plant
  // with the torques held (the Panda's joints are all revolute: q + dt v).
  const double dt = 1e-3;
  Eigen::VectorXd qd = q, vd = v * 0.5, ad = a * 0.5, command(7), e(7), ed(7);
  Eigen::VectorXd k1(7), k2(7), k3(7), k4(7), qs(7), vs(7), qn(7), vn(7);
  auto rk4 = [&](const Eigen::VectorXd& torque) {
    k1 = aba(model, data, q, v, torque);
    qs = q + 0.5 * dt * v; vs = v + 0.5 * dt * k1;
    k2 = aba(model, data, qs, vs, torque);
    qs = q + 0.5 * dt * vs; Eigen::VectorXd v2 = v + 0.5 * dt * k2;
    k3 = aba(model, data, qs, v2, torque);
    qs = q + dt * v2; Eigen::VectorXd v3 = v + dt * k3;
    k4 = aba(model, data, qs, v3, torque);
    qn = q + dt / 6.0 * (v + 2.0 * vs + 2.0 * v2 + v3);
    vn = v + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  };
  printf("panda/computed_torque_step %.1f ns\n", median_ns([&] {
    e = q - qd; ed = v - vd;
    command = ad - 20.0 * ed - 100.0 * e;
    Eigen::VectorXd torque = rnea(model, data, q, v, command);
    crba(model, data, q);  // V = s' H s, as manip records it
    rk4(torque);
    asm volatile("" ::: "memory"); }));
  printf("panda/sliding_step %.1f ns\n", median_ns([&] {
    e = q - qd; ed = v - vd;
    Eigen::VectorXd s = ed + 10.0 * e, vr = vd - 10.0 * e, ar = ad - 10.0 * ed;
    crba(model, data, q);
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
    computeCoriolisMatrix(model, data, q, v);
    computeGeneralizedGravity(model, data, q);
    Eigen::VectorXd torque = data.M * ar + data.C * vr + data.g;
    for (int i = 0; i < 7; ++i) torque[i] -= 20.0 * std::clamp(s[i] / 0.05, -1.0, 1.0);
    rk4(torque);
    asm volatile("" ::: "memory"); }));
#ifdef WITH_COAL
  // The capsules of panda.urdf: (joint, a, b, radius) in the joint's frame
  // (joint 0: the base); pairs on the same or adjacent joints, and the
  // SRDF's two-apart pairs, are not checked.
  struct Cap { int joint; double a[3], b[3], r; };
  const Cap caps[] = {
    {0, {0,0,0.03}, {0,0,0.16}, 0.09}, {1, {0,0,-0.19}, {0,0,0}, 0.075},
    {2, {0,0,0}, {0,-0.2,0}, 0.075}, {3, {0,0,-0.12}, {0,0,-0.02}, 0.07},
    {3, {0,0,0}, {0.0825,0,0}, 0.06}, {4, {0,0,0}, {-0.0825,0.09,0}, 0.07},
    {5, {0,0.04,-0.26}, {0,0.02,-0.1}, 0.06}, {5, {0,0,-0.05}, {0,0,0}, 0.065},
    {6, {0,0,0}, {0.088,0,0}, 0.06}, {7, {0,0,-0.02}, {0,0,0.08}, 0.055}};
  GeometryModel geom;
  for (const Cap& c : caps) {
    Eigen::Vector3d a(c.a[0], c.a[1], c.a[2]), b(c.b[0], c.b[1], c.b[2]);
    Eigen::Vector3d d = b - a;
    Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d.normalized()).toRotationMatrix();
    auto shape = std::make_shared<coal::Capsule>(c.r, d.norm());
    geom.addGeometryObject(GeometryObject("c" + std::to_string(geom.ngeoms), (JointIndex)c.joint, SE3(R, 0.5 * (a + b)), shape));
  }
  for (std::size_t i = 0; i < geom.ngeoms; ++i)
    for (std::size_t j = i + 1; j < geom.ngeoms; ++j) {
      int ji = (int)geom.geometryObjects[i].parentJoint, jj = (int)geom.geometryObjects[j].parentJoint;
      if (std::abs(ji - jj) <= 1) continue;
      int lo = std::min(ji, jj), hi = std::max(ji, jj);
      if (hi - lo == 2 && (lo == 0 || lo == 1 || lo == 2 || lo == 3 || lo == 5)) continue;
      geom.addCollisionPair(CollisionPair(i, j));
    }
  GeometryData gdata(geom);
  Eigen::VectorXd qc(7);
  qc << 0.3, -0.6, 0.2, -2.3, 0.4, 1.4, -0.3;
  computeDistances(model, data, geom, gdata, qc);
  printf("panda/self_distances (%zu pairs, nearest %.6f m) %.1f ns\n", geom.collisionPairs.size(),
         std::min_element(gdata.distanceResults.begin(), gdata.distanceResults.end(),
           [](const coal::DistanceResult& x, const coal::DistanceResult& y) { return x.min_distance < y.min_distance; })->min_distance,
         median_ns([&] { computeDistances(model, data, geom, gdata, qc); asm volatile("" ::: "memory"); }));
#endif
}
