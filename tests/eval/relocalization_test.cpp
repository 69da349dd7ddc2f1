#include "eval/relocalization.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::PoseNear;

Frame frame_at(const Rigid3& world_from_cam, const std::string& name) {
  Frame f;
  f.name = name;
  f.world_from_cam = world_from_cam;
  f.camera = Camera{525.0 / 4, 525.0 / 4, 80, 60, 160, 120};
  return f;
}

TEST(Relocalization, CompositionWithTheTrueRelativePoseIsExact) {
  for (int i = 0; i < 100; ++i) {
    const Rigid3 world_from_anchor = test::random_pose(5.0);
    const Rigid3 world_from_query = test::random_pose(5.0);
    const Rigid3 anchor_from_query = relative_pose(world_from_anchor, world_from_query);
    EXPECT_THAT(compose_query_pose(world_from_anchor, anchor_from_query),
                PoseNear(world_from_query, 1e-9, 1e-12));
  }
}

TEST(Relocalization, OraclePredictorGivesZeroErrorsAndRetrievalOnlyDoesNot) {
  // Map: a row of cameras along x looking along +z; queries between them.
  std::vector<Frame> map, queries;
  for (int i = 0; i < 6; ++i) {
    map.push_back(frame_at(Rigid3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.5 * i, 0, 0)),
                           "map" + std::to_string(i)));
  }
  for (int i = 0; i < 4; ++i) {
    const Eigen::Quaterniond yaw(Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitY()));
    queries.push_back(
        frame_at(Rigid3(yaw, Eigen::Vector3d(0.5 * i + 0.2, 0.1, 0)), "query" + std::to_string(i)));
  }
  Neighbours neighbours;
  neighbours.k = 2;
  for (int q = 0; q < 4; ++q) {
    neighbours.index.insert(neighbours.index.end(), {q, q + 1});
    neighbours.similarity.insert(neighbours.similarity.end(), {0.9f, 0.8f});
  }
  const RelativePosePredictor oracle = [&](const std::vector<uint32_t>& a,
                                           const std::vector<uint32_t>& q) {
    std::vector<Rigid3> out;
    for (size_t i = 0; i < a.size(); ++i) {
      out.push_back(relative_pose(map[a[i]].world_from_cam, queries[q[i]].world_from_cam));
    }
    return out;
  };
  RelocOptions options;
  options.retrieval.k = 2;
  const RelocResult r = relocalize_queries(map, queries, neighbours, oracle, oracle, options);
  ASSERT_EQ(r.queries.size(), 4u);
  EXPECT_LT(r.top1.median_t, 1e-12);
  EXPECT_LT(r.fused.median_t, 1e-9);
  EXPECT_LT(r.fused.median_r, 1e-6);
  EXPECT_DOUBLE_EQ(r.top1.within[0], 1.0);
  // Retrieval only: the anchor's own pose, sqrt(0.2^2 + 0.1^2) from each query.
  EXPECT_NEAR(r.retrieval.median_t, std::sqrt(0.05), 1e-12);
  for (const RelocQuery& q : r.queries) {
    EXPECT_THAT(q.top1, PoseNear(queries[q.query].world_from_cam, 1e-9, 1e-12));
    EXPECT_EQ(q.anchors.size(), 2u);
    EXPECT_GT(q.anchor_overlap, 0.5);             // nearby cameras looking the same way
    EXPECT_GE(q.best_overlap, q.anchor_overlap);  // the oracle retrieval is at least as good
  }
  EXPECT_DOUBLE_EQ(r.overlapping_fraction, 1.0);
}

TEST(Relocalization, NeighboursMustMatchTheQueries) {
  std::vector<Frame> map = {frame_at(Rigid3(), "a")};
  std::vector<Frame> queries = {frame_at(Rigid3(), "q"), frame_at(Rigid3(), "r")};
  Neighbours neighbours;
  neighbours.k = 1;
  neighbours.index = {0};
  neighbours.similarity = {1.0f};
  const RelativePosePredictor identity = [](const std::vector<uint32_t>& a,
                                            const std::vector<uint32_t>&) {
    return std::vector<Rigid3>(a.size());
  };
  EXPECT_THROW(relocalize_queries(map, queries, neighbours, identity, {}, RelocOptions()),
               InputError);
  neighbours.index = {0, 3};
  neighbours.similarity = {1.0f, 1.0f};
  EXPECT_THROW(relocalize_queries(map, queries, neighbours, identity, {}, RelocOptions()),
               InputError);
}

TEST(Fusion, IdenticalPosesFuseToThatPose) {
  const Rigid3 pose = test::random_pose(3.0);
  const std::vector<Rigid3> poses(5, pose);
  for (FusionMethod method :
       {FusionMethod::kTop1, FusionMethod::kMedian, FusionMethod::kTrimmedMean}) {
    FusionOptions options;
    options.method = method;
    EXPECT_THAT(fuse_poses(poses, options), PoseNear(pose, 1e-7, 1e-9)) << to_string(method);
  }
}

TEST(Fusion, MedianAndTrimmedMeanIgnoreAnOutlier) {
  const Rigid3 centre = test::random_pose(1.0);
  std::vector<Rigid3> poses;
  const Eigen::Vector3d offsets[] = {{0.01, 0, 0}, {-0.01, 0, 0}, {0, 0.01, 0}, {0, -0.01, 0}};
  for (const Eigen::Vector3d& o : offsets)
    poses.push_back(Rigid3(centre.rotation, centre.translation + o));
  // A wrong retrieval: 5 m away and rotated by 90 degrees.
  poses.push_back(Rigid3(
      centre.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())),
      centre.translation + Eigen::Vector3d(5, 0, 0)));
  FusionOptions median;
  median.method = FusionMethod::kMedian;
  const Rigid3 m = fuse_poses(poses, median);
  EXPECT_LT((m.translation - centre.translation).norm(), 0.01);
  EXPECT_LT(angular_distance_deg(m, centre), 1.0);
  FusionOptions trimmed;
  trimmed.method = FusionMethod::kTrimmedMean;
  trimmed.trim = 0.2;  // keeps ceil(0.8 * 5) = 4
  EXPECT_THAT(fuse_poses(poses, trimmed), PoseNear(centre, 1e-6, 1e-9));
  EXPECT_THROW(fuse_poses({}, median), InputError);
}

TEST(Fusion, GeometricMedianHandWorked) {
  // Collinear 0, 1, 10: the median is the middle point (the mean would be 11/3).
  Eigen::MatrixXd points(1, 3);
  points << 0, 1, 10;
  EXPECT_NEAR(geometric_median(points)(0), 1.0, 1e-6);
  // The vertices of an equilateral triangle: its centre.
  Eigen::MatrixXd triangle(2, 3);
  triangle << 0, 1, 0.5, 0, 0, std::sqrt(3.0) / 2;
  const Eigen::VectorXd c = geometric_median(triangle);
  EXPECT_NEAR(c(0), 0.5, 1e-6);
  EXPECT_NEAR(c(1), std::sqrt(3.0) / 6, 1e-6);
}

TEST(Fusion, ChordalMeanIgnoresQuaternionSigns) {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond minus_b(-b.w(), -b.x(), -b.y(), -b.z());
  const Eigen::Quaterniond m = chordal_mean({a, minus_b});
  EXPECT_NEAR(rotation_angle_deg(m), 0.3 * 180 / M_PI, 1e-9);
  EXPECT_GE(m.w(), 0.0);
}

TEST(Fusion, OptionsAreChecked) {
  FusionOptions options;
  options.trim = 1.0;
  EXPECT_THROW(options.check(), ConfigError);
  EXPECT_THROW(parse_fusion_method("mean"), ConfigError);
  EXPECT_EQ(parse_fusion_method("trimmed_mean"), FusionMethod::kTrimmedMean);
}

}  // namespace
}  // namespace rpr
