#include "data/pair_file.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;

PairSet sample_set() {
  PairSet set;
  set.info.scene = "chess";
  set.info.format = "pose_list";
  set.info.root = "/data/chess";
  set.info.anchor_split = "train";
  set.info.query_split = "test";
  set.info.anchor_names = {"a0", "a1", "a2"};
  set.info.query_names = {"q0", "q1"};
  set.info.overlap.frustum.far = 4.5;
  set.info.overlap.symmetry = OverlapSymmetry::kMean;
  for (uint32_t a = 0; a < 3; ++a) {
    for (uint32_t q = 0; q < 2; ++q) {
      PairRecord p;
      p.anchor = a;
      p.query = q;
      p.score = 0.1f + 0.15f * (a * 2 + q);
      set_label(&p, test::random_pose());
      set.pairs.push_back(p);
    }
  }
  return set;
}

TEST(PairFile, RoundTrip) {
  TempDir dir;
  const PairSet set = sample_set();
  write_pair_set(dir.file("pairs.npy"), set);
  const PairSet back = read_pair_set(dir.file("pairs.npy"));
  ASSERT_EQ(back.pairs.size(), set.pairs.size());
  EXPECT_EQ(std::memcmp(back.pairs.data(), set.pairs.data(), set.pairs.size() * sizeof(PairRecord)),
            0);
  EXPECT_EQ(back.info.anchor_names, set.info.anchor_names);
  EXPECT_EQ(back.info.query_names, set.info.query_names);
  EXPECT_EQ(back.info.scene, "chess");
  EXPECT_EQ(back.info.query_split, "test");
  EXPECT_EQ(back.info.overlap.frustum, set.info.overlap.frustum);
  EXPECT_EQ(back.info.overlap.symmetry, OverlapSymmetry::kMean);
}

TEST(PairFile, GridVariantsAreStoredAndOldSidecarsReadAsDefaults) {
  TempDir dir;
  PairSet set = sample_set();
  set.info.overlap.frustum.depth_spacing = DepthSpacing::kVolume;
  set.info.overlap.frustum.near_plane = NearPlane::kFocal;
  write_pair_set(dir.file("pairs.npy"), set);
  std::ifstream side(dir.file("pairs.json"));
  const std::string text((std::istreambuf_iterator<char>(side)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"depth_spacing\": \"volume\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"near_plane\": \"focal\""), std::string::npos) << text;
  const PairSet back = read_pair_set(dir.file("pairs.npy"));
  EXPECT_EQ(back.info.overlap.frustum.depth_spacing, DepthSpacing::kVolume);
  EXPECT_EQ(back.info.overlap.frustum.near_plane, NearPlane::kFocal);
  // A sidecar written before the variants existed (no such entries) reads as depth / distance.
  std::string old = text;
  for (const std::string entry :
       {"  \"depth_spacing\": \"volume\",\n", "  \"near_plane\": \"focal\",\n"}) {
    const size_t at = old.find(entry);
    ASSERT_NE(at, std::string::npos) << entry << " in " << old;
    old.erase(at, entry.size());
  }
  test::write_file(dir.file("pairs.json"), old);
  const PairSet legacy = read_pair_set(dir.file("pairs.npy"));
  EXPECT_EQ(legacy.info.overlap.frustum.depth_spacing, DepthSpacing::kDepth);
  EXPECT_EQ(legacy.info.overlap.frustum.near_plane, NearPlane::kDistance);
}

TEST(PairFile, LabelCanonicalSign) {
  PairRecord p;
  const Rigid3 t = Rigid3::from_wxyz(-0.5, 0.5, 0.5, 0.5, {1, 2, 3});
  set_label(&p, t);
  EXPECT_GT(p.qw, 0.0f);
  EXPECT_THAT(p.anchor_from_query(), test::PoseNear(t, 1e-4, 1e-6));
  EXPECT_NEAR(p.translation_norm(), std::sqrt(14.0), 1e-6);
}

TEST(PairFile, NumpyReadsIt) {
  if (std::system("/usr/bin/python3 -c 'import numpy' 2>/dev/null") != 0) {
    GTEST_SKIP() << "python3-numpy not available";
  }
  TempDir dir;
  const PairSet set = sample_set();
  write_pair_set(dir.file("pairs.npy"), set);
  const std::string script = dir.file("check.py");
  test::write_file(script,
                   "import json, sys, numpy as np\n"
                   "p = np.load(sys.argv[1])\n"
                   "side = json.load(open(sys.argv[1][:-4] + '.json'))\n"
                   "assert p.shape == (6,), p.shape\n"
                   "assert list(p.dtype.names) == "
                   "['anchor','query','score','qw','qx','qy','qz','tx','ty','tz']\n"
                   "assert side['count'] == 6 and side['query_frames'] == ['q0', 'q1']\n"
                   "assert side['overlap']['far'] == 4.5\n"
                   "print(' '.join('%d %d %.9g %.9g' % (r['anchor'], r['query'], r['score'], "
                   "r['tz']) for r in p))\n");
  const std::string out = dir.file("out.txt");
  ASSERT_EQ(std::system(
                ("/usr/bin/python3 " + script + " " + dir.file("pairs.npy") + " > " + out).c_str()),
            0);
  std::ifstream in(out);
  for (const PairRecord& p : set.pairs) {
    uint32_t a, q;
    float score, tz;
    in >> a >> q >> score >> tz;
    EXPECT_EQ(a, p.anchor);
    EXPECT_EQ(q, p.query);
    EXPECT_EQ(score, p.score);
    EXPECT_EQ(tz, p.tz);
  }
}

TEST(PairFile, BadFilesAreClearErrors) {
  TempDir dir;
  const PairSet set = sample_set();
  const std::string npy = dir.file("pairs.npy");
  write_pair_set(npy, set);
  // Truncated array.
  std::ifstream in(npy, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  test::write_file(dir.file("short.npy"), bytes.substr(0, bytes.size() - 10));
  std::filesystem::copy_file(dir.file("pairs.json"), dir.file("short.json"));
  try {
    read_pair_set(dir.file("short.npy"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  // Missing sidecar; not an npy.
  EXPECT_THROW(read_pair_set(dir.file("missing.npy")), InputError);
  test::write_file(dir.file("junk.npy"), "hello");
  std::filesystem::copy_file(dir.file("pairs.json"), dir.file("junk.json"));
  EXPECT_THROW(read_pair_set(dir.file("junk.npy")), InputError);
  // Sidecar count disagrees.
  PairSet fewer = set;
  fewer.pairs.pop_back();
  write_pair_set(dir.file("fewer.npy"), fewer);
  std::filesystem::copy_file(dir.file("pairs.json"), dir.file("fewer.json"),
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_THROW(read_pair_set(dir.file("fewer.npy")), InputError);
}

TEST(PairFile, FilterAndEmptyRangeMessage) {
  const PairSet set = sample_set();  // scores 0.1 .. 0.85
  const PairSet kept = filter_pairs(set, 0.3, 0.6);
  for (const PairRecord& p : kept.pairs) {
    EXPECT_GE(p.score, 0.3f);
    EXPECT_LE(p.score, 0.6f);
  }
  EXPECT_EQ(kept.pairs.size(), 2u);
  EXPECT_DOUBLE_EQ(kept.info.min_score, 0.3);
  try {
    filter_pairs(set, 0.9, 1.0);
    FAIL();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("[0.9, 1]"), std::string::npos) << message;
    EXPECT_NE(message.find("have scores in [0.1, 0.85]"), std::string::npos) << message;
  }
}

TEST(PairFile, CsvExport) {
  TempDir dir;
  write_pairs_csv(dir.file("p.csv"), sample_set());
  std::ifstream in(dir.file("p.csv"));
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "anchor,query,anchor_name,query_name,score,qw,qx,qy,qz,tx,ty,tz");
  EXPECT_EQ(first.substr(0, 15), "0,0,a0,q0,0.100");
}

}  // namespace
}  // namespace rpr
