#include "model/naive_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "model/model.h"
#include "test_util.h"
#include "torch_test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::max_abs_diff;
using test::TempDir;
using test::TorchTest;

using NaiveModelTest = TorchTest;

// Labels scattered around a common pose, as training pairs are.
std::vector<Rigid3> scattered_labels(int n) {
  const Rigid3 centre = test::random_pose(1.0);
  std::vector<Rigid3> labels;
  for (int i = 0; i < n; ++i) {
    const Rigid3 noise = test::random_pose(0.5);
    // Up to about 30 degrees away from the centre's rotation.
    const Eigen::Quaterniond small = Eigen::Quaterniond::Identity().slerp(1.0 / 6, noise.rotation);
    labels.emplace_back(centre.rotation * small, centre.translation + noise.translation);
  }
  return labels;
}

// Independent chordal L2 mean: the rotation nearest (Frobenius) to the mean rotation matrix,
// by SVD projection.
Eigen::Quaterniond chordal_mean_svd(const std::vector<Rigid3>& labels) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Rigid3& l : labels) sum += l.rotation_matrix();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return Eigen::Quaterniond(svd.matrixU() * d * svd.matrixV().transpose());
}

TEST_F(NaiveModelTest, PredictsTheMeanLabel) {
  const std::vector<Rigid3> labels = scattered_labels(200);
  NaiveModel naive;
  naive->fit(labels);

  Eigen::Vector3d mean_t = Eigen::Vector3d::Zero();
  for (const Rigid3& l : labels) mean_t += l.translation;
  mean_t /= static_cast<double>(labels.size());
  const Eigen::Quaterniond mean_q = chordal_mean_svd(labels);

  const PosePrediction pred = naive->forward(torch::zeros({5, 2, 3, 8, 8}));
  ASSERT_EQ(pred.translation.sizes().vec(), (std::vector<int64_t>{5, 3}));
  ASSERT_EQ(pred.rotation.sizes().vec(), (std::vector<int64_t>{5, 4}));
  for (int row = 0; row < 5; ++row) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(pred.translation[row][k].item<double>(), mean_t[k], 1e-5);
    }
    const Eigen::Quaterniond q(
        pred.rotation[row][0].item<double>(), pred.rotation[row][1].item<double>(),
        pred.rotation[row][2].item<double>(), pred.rotation[row][3].item<double>());
    EXPECT_NEAR(q.norm(), 1.0, 1e-6);
    EXPECT_GE(q.w(), 0.0);
    EXPECT_LT(rotation_angle_deg(q.normalized().inverse() * mean_q), 1e-3);
  }
  // decode() gives the same prediction, ignoring the descriptors.
  const PosePrediction decoded = naive->decode(torch::randn({5, 7}), torch::randn({5, 7}));
  EXPECT_TRUE(torch::equal(decoded.translation, pred.translation));
  EXPECT_TRUE(torch::equal(decoded.rotation, pred.rotation));
}

TEST_F(NaiveModelTest, MeanRotationIgnoresQuaternionSigns) {
  const std::vector<Rigid3> labels = scattered_labels(50);
  const PoseTensors tensors = pose_tensors(labels);
  torch::Tensor flipped = tensors.rotation.clone();
  flipped.slice(0, 0, 50, 2).neg_();  // every other label as -q
  NaiveModel a, b;
  a->fit(tensors.translation, tensors.rotation);
  b->fit(tensors.translation, flipped);
  EXPECT_LT(max_abs_diff(a->rotation(), b->rotation()), 1e-6);
  // And it is the chordal mean of the rotations.
  EXPECT_LT(rotation_angle_deg(
                Eigen::Quaterniond(a->rotation()[0].item<double>(), a->rotation()[1].item<double>(),
                                   a->rotation()[2].item<double>(), a->rotation()[3].item<double>())
                    .normalized()
                    .inverse() *
                chordal_mean_svd(labels)),
            1e-3);
}

TEST_F(NaiveModelTest, SavedAndLoadedLikeACheckpoint) {
  TempDir dir;
  ModelOptions options;
  options.type = ModelType::kNaive;
  Model model = build_model(options);
  ASSERT_TRUE(model.naive);
  EXPECT_FALSE(model.siamese);
  model.naive->fit(scattered_labels(20));
  save_model(dir.file("naive.pt"), model);

  Model loaded = load_model(dir.file("naive.pt"));
  EXPECT_EQ(loaded.options.type, ModelType::kNaive);
  ASSERT_TRUE(loaded.naive);
  const torch::Tensor pairs = torch::zeros({3, 2, 3, 8, 8});
  EXPECT_TRUE(torch::equal(loaded.forward(pairs).translation, model.forward(pairs).translation));
  EXPECT_TRUE(torch::equal(loaded.forward(pairs).rotation, model.forward(pairs).rotation));
}

TEST_F(NaiveModelTest, RejectsEmptyOrMisshapenLabels) {
  NaiveModel naive;
  EXPECT_THROW(naive->fit(std::vector<Rigid3>{}), InputError);
  EXPECT_THROW(naive->fit(torch::zeros({4, 3}), torch::zeros({3, 4})), InputError);
  EXPECT_THROW(naive->forward(torch::zeros({4, 3, 8, 8})), InputError);
}

}  // namespace
}  // namespace rpr
