// Pinocchio timings of the tree benchmarks of `cargo bench -p manip-kinematics
// --bench kinematics` and `cargo bench -p manip-dynamics --bench dynamics` on the
// same dual Panda (crates/models/urdf/dual_panda.urdf) and the same state:
// `dual_panda/forward` (forwardKinematics), `dual_panda/frame_jacobians`
// (computeJointJacobians, updateFramePlacements and both hands'
// LOCAL_WORLD_ALIGNED frame Jacobians), `dual_panda/crba`, `dual_panda/rnea` and
// `dual_panda/aba`. Median of 51 batches.
//
// Build (Pinocchio 4.1 from `pip install pin cmeel-eigen`, P = its cmeel.prefix):
//   g++ -O3 -march=native -DNDEBUG -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS \
//     -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
//     -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -std=c++17 pinocchio_tree_bench.cpp -I$P/include -I$P/include/eigen3 \
//     -L$P/lib -lpinocchio_default -lboost_serialization -Wl,-rpath,$P/lib \
//     -o pinocchio_tree_bench
// The model is the one Pinocchio's Python bindings parse from the URDF (the
// pip wheel ships no urdfdom headers for the C++ parser), saved in binary:
//   python3 -c "import pinocchio as pin; \
//     pin.buildModelFromUrdf('crates/models/urdf/dual_panda.urdf').saveToBinary('dual_panda.bin')"
//   ./pinocchio_tree_bench dual_panda.bin [panda.bin]
// (panda.bin the same of crates/models/urdf/panda.urdf, for
// `panda/frame_jacobian_tcp`).
#include <pinocchio/serialization.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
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
int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: pinocchio_tree_bench DUAL_PANDA_MODEL.bin\n");
    return 2;
  }
  Model model;
  model.loadFromBinary(argv[1]);
  Data data(model);
  // The configuration of the Rust bench: q_i = 0.1 i - 0.6 in manip's
  // order, which is Pinocchio's (depth first, children in file order).
  Eigen::VectorXd q(model.nq);
  for (int i = 0; i < model.nq; ++i) q[i] = 0.1 * i - 0.6;
  const auto left = model.getFrameId("left_panda_link8");
  const auto right = model.getFrameId("right_panda_link8");
  Data::Matrix6x jl = Data::Matrix6x::Zero(6, model.nv), jr = jl;
  std::printf("dual_panda/forward %.1f ns\n", median_ns([&] {
    forwardKinematics(model, data, q);
    asm volatile("" ::: "memory");
  }));
  std::printf("dual_panda/frame_jacobians %.1f ns\n", median_ns([&] {
    computeJointJacobians(model, data, q);
    updateFramePlacements(model, data);
    getFrameJacobian(model, data, left, LOCAL_WORLD_ALIGNED, jl);
    getFrameJacobian(model, data, right, LOCAL_WORLD_ALIGNED, jr);
    asm volatile("" ::: "memory");
  }));
  Eigen::VectorXd v(model.nv), half = Eigen::VectorXd::Constant(model.nv, 0.5);
  for (int i = 0; i < model.nv; ++i) v[i] = 0.05 * i - 0.3;
  std::printf("dual_panda/crba %.1f ns\n", median_ns([&] {
    crba(model, data, q);
    asm volatile("" ::: "memory");
  }));
  std::printf("dual_panda/rnea %.1f ns\n", median_ns([&] {
    rnea(model, data, q, v, half);
    asm volatile("" ::: "memory");
  }));
  std::printf("dual_panda/aba %.1f ns\n", median_ns([&] {
    aba(model, data, q, v, half);
    asm volatile("" ::: "memory");
  }));
  // panda/frame_jacobian_tcp: the Panda of panda.urdf (argv[2], saved as
  // above) with a TCP 0.1034 m beyond the flange, turned -45 deg about it.
  if (argc > 2) {
    Model panda;
    panda.loadFromBinary(argv[2]);
    const auto flange = panda.getFrameId("panda_link8");
    const SE3 tool(Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                   Eigen::Vector3d(0, 0, 0.1034));
    const auto tcp = panda.addFrame(Frame("tcp", panda.frames[flange].parentJoint, flange,
                                          panda.frames[flange].placement * tool, OP_FRAME));
    Data pd(panda);
    Eigen::VectorXd pq(7);
    pq << 0.1, -0.4, 0.3, -2.0, 0.2, 1.6, 0.7;
    Data::Matrix6x jt = Data::Matrix6x::Zero(6, 7);
    std::printf("panda/frame_jacobian_tcp %.1f ns\n", median_ns([&] {
      computeFrameJacobian(panda, pd, pq, tcp, LOCAL_WORLD_ALIGNED, jt);
      asm volatile("" ::: "memory");
    }));
  }
  return 0;
}
