// Writes the binary seed inputs of the fuzz corpora with rpr's own writers (scripts/fuzz.sh runs
// it): pair files (write_pair_set; the .npy alone for the npy target, the .npy + separator +
// sidecar for pair_file), tiny PNG / JPEG colour images and a 16-bit depth PNG (OpenCV's
// encoders, as rpr synth writes them), and, in the torch build, model checkpoints (save_model).
// usage: make_seeds CORPUS_DIR   (writes CORPUS_DIR/<target>/<seed>)
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "data/pair_file.h"
#include "fuzz_util.h"
#ifdef RPR_FUZZ_WITH_TORCH
#include "model/model.h"
#endif

namespace {

namespace fs = std::filesystem;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const std::string& bytes) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

rpr::PairSet pair_set(const std::string& method) {
  rpr::PairSet set;
  rpr::PairSetInfo& info = set.info;
  info.scene = "heads";
  info.format = "pose_list";
  info.root = "data/real_poses/7scenes/heads/pgt_sfm";
  info.anchor_split = "train";
  info.query_split = "test";
  info.anchor_source = info.root + "/heads_train.txt";
  info.query_source = info.root + "/heads_test.txt";
  info.anchor_names = {"seq-02/frame-000000.color.png", "seq-02/frame-000001.color.png"};
  info.query_names = {"seq-01/frame-000000.color.png", "seq-01/frame-000001.color.png",
                      "seq-01/frame-000002.color.png"};
  info.method = method;
  info.overlap = rpr::OverlapOptions::indoor();
  info.min_score = 0.1;
  for (uint32_t a = 0; a < 2; ++a) {
    for (uint32_t q = 0; q < 3; ++q) {
      rpr::PairRecord record;
      record.anchor = a;
      record.query = q;
      record.score = 0.2f + 0.1f * static_cast<float>(a + q);
      rpr::set_label(&record, rpr::Rigid3::from_wxyz(0.99, 0.1, 0.0, 0.05, {0.1, -0.2, 0.3}));
      set.pairs.push_back(record);
    }
  }
  return set;
}

void pair_seeds(const std::string& corpus) {
  const std::string scratch = rpr::fuzz::temp_dir();
  for (const std::string method : {"frustum", "depth"}) {
    const std::string npy = scratch + "/pairs_" + method + ".npy";
    rpr::write_pair_set(npy, pair_set(method));
    const std::string array = read_bytes(npy);
    const std::string sidecar = read_bytes(rpr::pair_sidecar_path(npy));
    write_bytes(corpus + "/npy/pairs_" + method + ".npy", array);
    write_bytes(corpus + "/pair_file/pairs_" + method,
                array + "\n--- rpr sidecar ---\n" + sidecar);  // pair_file_fuzzer's separator
  }
}

void image_seeds(const std::string& corpus) {
  cv::Mat colour(6, 8, CV_8UC3);
  for (int y = 0; y < colour.rows; ++y) {
    for (int x = 0; x < colour.cols; ++x)
      colour.at<cv::Vec3b>(y, x) = cv::Vec3b(20 * x, 30 * y, 90);
  }
  cv::Mat depth(6, 8, CV_16UC1, cv::Scalar(1500));
  depth.at<uint16_t>(2, 3) = 0;
  const std::string dir = corpus + "/image";
  fs::create_directories(dir);
  std::vector<uint8_t> bytes;
  const auto save = [&](const std::string& name, const std::string& ext, const cv::Mat& image) {
    if (!cv::imencode(ext, image, bytes)) throw std::runtime_error("cannot encode " + name);
    write_bytes(dir + "/" + name, std::string(bytes.begin(), bytes.end()));
  };
  save("colour.png", ".png", colour);
  save("colour.jpg", ".jpg", colour);
  save("depth.png", ".png", depth);
}

#ifdef RPR_FUZZ_WITH_TORCH
void checkpoint_seeds(const std::string& corpus) {
  fs::create_directories(corpus + "/checkpoint");
  rpr::ModelOptions naive;
  naive.type = rpr::ModelType::kNaive;
  rpr::save_model(corpus + "/checkpoint/naive.pt", rpr::build_model(naive));
  rpr::ModelOptions tiny;  // the smallest Siamese model: ResNet-18 of width 4
  tiny.siamese.backbone.width = 4;
  tiny.siamese.descriptor_dim = 8;
  tiny.siamese.decoder_hidden = {8};
  rpr::save_model(corpus + "/checkpoint/siamese_tiny.pt", rpr::build_model(tiny));
}
#endif

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seeds CORPUS_DIR\n";
    return 2;
  }
  const std::string corpus = argv[1];
  try {
    pair_seeds(corpus);
    image_seeds(corpus);
#ifdef RPR_FUZZ_WITH_TORCH
    checkpoint_seeds(corpus);
#endif
  } catch (const std::exception& e) {
    std::cerr << "make_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
