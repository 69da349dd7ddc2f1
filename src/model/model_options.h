#pragma once
// The model room's option structs (architecture, model type, loss) and their names, without
// libtorch: the configuration readers and the commands that only read or print options include
// this instead of the module headers (model/backbone.h, rpr_model.h, model.h, loss.h).

#include <array>
#include <string>
#include <vector>

namespace rpr {

// The first layers before the residual stages.
enum class StemType {
  kStandard,  // "standard": 7x7 stride-2 conv, BN, ReLU, 3x3 stride-2 max pool (output stride 32)
  kLight,     // "light": 3x3 stride-2 conv, BN, ReLU, no max pool (output stride 16), for
              // small inputs (e.g. 64..160 pixels); its conv1 does not take ImageNet weights
};

// "standard" / "light"; parse_stem_type throws ConfigError naming the accepted values.
std::string to_string(StemType stem);
StemType parse_stem_type(const std::string& text);

struct BackboneOptions {
  int depth = 18;                       // 18, 34 (BasicBlock) or 50 (Bottleneck)
  int width = 64;                       // channels of the stem and first stage (torchvision:
                                        // 64); stage i has width * 2^i (x4 after Bottleneck)
  StemType stem = StemType::kStandard;  // see StemType

  // Throws ConfigError naming the field ("depth must be 18, 34 or 50 (got 20)").
  void check() const;
};

// What the pose decoder sees of a pair.
enum class DecoderInput {
  // "descriptors": the MLP on the two retrieval descriptors [d_anchor, d_query] (PoseDecoder).
  kDescriptors,
  // "correlation": the cosine similarities between every cell of the anchor's feature map and
  // every cell of the query's (CorrelationDecoder): where each part of one image went in the
  // other, not what the room looks like.
  kCorrelation,
};

// "descriptors" / "correlation"; parse_decoder_input throws ConfigError naming the values.
std::string to_string(DecoderInput input);
DecoderInput parse_decoder_input(const std::string& text);

struct RprModelOptions {
  BackboneOptions backbone;  // the shared feature extractor
  int descriptor_dim = 256;  // D: descriptor length (the decoder sees 2D)
  // Rows and columns of the average-pooling grid over the backbone's last feature map (adaptive
  // pooling, so any input size works). {1, 1}: global average pooling, which keeps what the
  // image shows but not where; a grid keeps the layout, which the relative pose between two
  // views of a room the model has never seen depends on.
  std::array<int, 2> pool_grid = {1, 1};
  std::vector<int> decoder_hidden = {512, 256};  // hidden widths of the decoder MLP, each
                                                 // Linear + ReLU; empty: heads on the 2D input
  DecoderInput decoder_input = DecoderInput::kDescriptors;
  // Correlation decoder only: channels of the per-cell features (a 1 x 1 projection of the
  // backbone's map, L2-normalised per cell) and the grid of cells the map is average-pooled to
  // (adaptive, so any input size gives the same decoder; 5 x 6 is the map of a 72 x 96 input
  // with the light stem).
  int correlation_dim = 64;
  std::array<int, 2> correlation_grid = {5, 6};
  // Which backbone stage's map is correlated: 4 (the last, output stride 16 with the light stem)
  // or 3 (twice as fine: [9, 12] cells for a 72 x 96 input).
  int correlation_stage = 4;
  // Correlation decoder only: channels of each image's own features per cell (a 1 x 1
  // projection of the same map, ReLU) stacked on the volume beside the cosines; 0: none. The
  // cosines say where each cell went, not how far away it is; these say what each cell shows,
  // e.g. how far a wall is, which the translation's length depends on.
  int correlation_context = 0;

  // Throws ConfigError naming the field; checks backbone with the "backbone." prefix.
  void check() const;
};

enum class ModelType {
  kSiamese,  // "siamese": RprModel, trained by gradient descent
  kNaive,    // "naive": NaiveModel, fit to the mean training label
};

// "siamese" / "naive"; parse_model_type throws ConfigError naming the accepted values.
std::string to_string(ModelType type);
ModelType parse_model_type(const std::string& text);

struct ModelOptions {
  ModelType type = ModelType::kSiamese;  // which model
  RprModelOptions siamese;               // architecture of the Siamese model (unused for naive)
  std::string pretrained;                // TorchScript file of a torchvision ResNet loaded into
                                         // the backbone by build_model (model/pretrained.h);
                                         // empty: random initialisation. Not stored in
                                         // checkpoints (their weights already include it)

  // Throws ConfigError naming the field (siamese fields without a prefix, as in the config).
  void check() const;
};

// The architecture (everything but `pretrained`) as one line of JSON, and back. The parser
// throws InputError naming `where` for malformed text or invalid values.
std::string model_options_json(const ModelOptions& options);
ModelOptions model_options_from_json(const std::string& json, const std::string& where);

enum class LossForm {
  kSquared,  // "squared": alpha^2 + beta^2 + exp(-alpha^2) L_t + exp(-beta^2) L_q
  kKendall,  // "kendall": s_t + s_q + exp(-s_t) L_t + exp(-s_q) L_q (unconstrained s)
};

// "squared" / "kendall"; parse_loss_form throws ConfigError naming the accepted values.
std::string to_string(LossForm form);
LossForm parse_loss_form(const std::string& text);

struct LossOptions {
  LossForm form = LossForm::kSquared;  // see LossForm
  double init_alpha = 1.0;             // initial alpha (s_t in Kendall's form)
  double init_beta = 1.0;              // initial beta (s_q in Kendall's form)

  // Throws ConfigError naming the field (the initial values must be finite, |value| <= 20).
  void check() const;
};

}  // namespace rpr
