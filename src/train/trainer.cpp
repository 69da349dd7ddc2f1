#include "train/trainer.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "metrics/metrics.h"
#include "model/checkpoint.h"
#include "train/compute_policy.h"
#include "train/csv_log.h"
#include "train/lr_schedule.h"
#include "train/train_data.h"
#include "train/trainer_state.h"
#include "util/blas_threads.h"
#include "util/cpu_features.h"
#include "util/error.h"
#include "util/files.h"
#include "util/float_env.h"
#include "util/progress.h"

namespace rpr {

namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kStepHeader = "step,epoch,loss,loss_t,loss_q,alpha,beta,lr,pairs_per_s";
constexpr const char* kSceneHeader = "epoch,step,scene,pairs,median_t,median_r,mase_t,mase_r";
constexpr const char* kEpochHeader =
    "epoch,step,loss,loss_t,loss_q,alpha,beta,lr,val_pairs,val_median_t_m,val_median_r_deg,"
    "val_mase_t,val_mase_r,val_mase_t_l2,val_mase_r_l2,seconds";

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A number as the CSV logs write it (printf %.6g).
std::string csv_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

NaivePrediction prediction_of(const NaiveModelImpl& naive) {
  const torch::Tensor t = naive.translation();
  const torch::Tensor q = naive.rotation();
  NaivePrediction prediction;
  prediction.translation =
      Eigen::Vector3d(t[0].item<double>(), t[1].item<double>(), t[2].item<double>());
  prediction.rotation = Eigen::Quaterniond(q[0].item<double>(), q[1].item<double>(),
                                           q[2].item<double>(), q[3].item<double>());
  return prediction;
}

class Trainer {
 public:
  Trainer(const TrainJob& job, const TrainControl& control) : job_(job), control_(control) {}

  TrainSummary run();

 private:
  void setup();
  void check_job();
  void check_run_directory() const;
  void build_models();
  void build_optimizer();
  void build_loaders();
  void write_run_files();
  void resume_from(const std::string& path);
  void save_checkpoint(const std::string& path);
  void set_training(bool training);
  void step_once(const Batch& batch, bool want_stop, bool* stop);
  void average_over_ranks(bool want_stop, double* loss, double* loss_t, double* loss_q, bool* stop);
  void log_window(int64_t b, double lr);
  ValidationResult validate();
  void end_epoch(TrainSummary* summary);
  std::string path(const char* name) const { return join_path(job_.run_dir, name); }
  bool is_writer() const { return rank_ == 0; }
  [[noreturn]] void non_finite(double loss, double loss_t, double loss_q) const;

  TrainJob job_;
  TrainControl control_;
  int rank_ = 0;
  int world_ = 1;
  std::unique_ptr<ProcessGroup> group_;
  std::unique_ptr<ScopedBlasThreads> blas_threads_;  // train.blas_threads, restored at the end
  Model model_;
  PoseLoss loss_{nullptr};
  Model naive_model_;  // the naive model fit on the training labels (naive.pt)
  NaiveModel naive_{nullptr};
  NaivePrediction naive_prediction_;
  std::vector<torch::Tensor> params_;
  std::unique_ptr<torch::optim::Adam> adam_;
  std::unique_ptr<PairLoader> loader_;
  std::unique_ptr<PairLoader> validation_loader_;
  int64_t steps_per_epoch_ = 0;
  int64_t total_steps_ = 0;
  TrainerState state_;
  int64_t saved_step_ = -1;  // step of the last checkpoint written
  std::string hash_;
  std::unique_ptr<CsvLog> step_log_;
  std::unique_ptr<CsvLog> epoch_log_;
  std::unique_ptr<CsvLog> scene_log_;                 // several scenes
  bool channels_last_ = false;                        // train.channels_last where it is safe
  torch::ScalarType backbone_dtype_ = torch::kFloat;  // train.precision, resolved for this CPU
  std::vector<Model> scene_naive_;                    // several scenes: each one's naive model
  std::vector<NaivePrediction> scene_prediction_;
  // Log window.
  double window_loss_ = 0, window_loss_t_ = 0, window_loss_q_ = 0;
  int64_t window_steps_ = 0;
  Clock::time_point window_start_;
  double last_lr_ = 0;
};

void Trainer::setup() {
  check_job();
  check_run_directory();
  build_models();
  build_optimizer();
  build_loaders();
  if (world_ > 1) group_ = std::make_unique<ProcessGroup>(job_.distributed);
  if (control_.resume) resume_from(path(kLastCheckpointFile));
  if (group_) {
    // Every rank starts from rank 0's parameters and buffers.
    torch::NoGradGuard no_grad;
    std::vector<torch::Tensor> tensors = params_;
    for (const torch::Tensor& b : model_.siamese->buffers()) tensors.push_back(b);
    group_->broadcast(tensors, 0);
  }
  // Written once the checkpoint (on resume) was accepted, so a refused resume changes nothing.
  if (is_writer()) write_run_files();
}

void Trainer::check_job() {
  if (job_.model.type != ModelType::kSiamese) {
    throw ConfigError(
        "model.type must be 'siamese' to train (the naive model is fit, not trained)");
  }
  if (!job_.train_pairs || job_.train_pairs->size() == 0) {
    throw InputError("no training pairs");
  }
  if (job_.run_dir.empty()) throw ConfigError("the run directory (--out) must be set");
  job_.train.check();
  job_.distributed.check();
  // Before the run directory is made: bf16 without bfloat16 instructions is refused here.
  backbone_dtype_ = backbone_dtype_for(job_.train.precision);
  rank_ = job_.distributed.rank;
  world_ = job_.distributed.world_size;
  torch::set_num_threads(job_.train.resolved_threads());
  blas_threads_ = std::make_unique<ScopedBlasThreads>(job_.train.blas_threads);
  spdlog::debug("train.blas_threads: {}", blas_threads_->description());
  spdlog::debug("subnormal floats: {}", flushes_subnormals() ? "flushed to zero (util/float_env.h)"
                                                             : "kept (slow on Intel CPUs)");
  hash_ = config_hash(job_.config_yaml);
}

void Trainer::check_run_directory() const {
  const std::string last = path(kLastCheckpointFile);
  if (!control_.resume && is_file(last)) {
    throw InputError(str_cat(job_.run_dir, ": the directory already holds a run (", last,
                             "); continue it with --resume ", job_.run_dir,
                             " or choose another --out"));
  }
  if (control_.resume && !is_file(last)) {
    throw InputError(str_cat(job_.run_dir, ": nothing to resume: ", last, " does not exist"));
  }
  if (is_writer()) {
    ensure_directory(job_.run_dir);
    ensure_directory(join_path(job_.run_dir, "checkpoints"));
  }
}

void Trainer::build_models() {
  // Model, loss, naive model, optimiser: all from the one seed.
  torch::manual_seed(job_.train.seed);
  model_ = build_model(job_.model);
  loss_ = PoseLoss(job_.loss);
  ModelOptions naive_options;
  naive_options.type = ModelType::kNaive;
  naive_model_ = build_model(naive_options);
  std::vector<Rigid3> labels = pair_labels(job_.train_pairs->pairs());
  if (job_.own_train_pairs > 0 && job_.own_train_pairs < labels.size()) {
    labels.resize(job_.own_train_pairs);  // not the repeats
  }
  naive_model_.naive->fit(labels);
  naive_ = naive_model_.naive;
  naive_prediction_ = prediction_of(*naive_);
  for (const SceneRange& scene : job_.scenes) {
    Model own = build_model(naive_options);
    own.naive->fit(
        std::vector<Rigid3>(labels.begin() + scene.train_begin, labels.begin() + scene.train_end));
    scene_naive_.push_back(own);
    scene_prediction_.push_back(prediction_of(*own.naive));
  }
  channels_last_ = use_channels_last(job_.train.channels_last, job_.model.siamese.backbone.width);
  if (channels_last_) to_channels_last(*model_.siamese);
  if (is_writer()) {
    const CpuBf16 cpu = cpu_bf16();
    spdlog::info("train.precision {}: the backbone's convolutions in {} (CPU: {})",
                 to_string(job_.train.precision),
                 backbone_dtype_ == torch::kBFloat16 ? "bfloat16" : "float", cpu.detail);
    spdlog::info("train.channels_last {}: the backbone in {} (CPU: {})",
                 to_string(job_.train.channels_last), channels_last_ ? "NHWC" : "NCHW",
                 cpu_avx512() ? "AVX-512" : "no AVX-512");
  }
  if (job_.train.init_from_naive) {
    torch::NoGradGuard no_grad;
    model_.siamese->set_decoder_bias(naive_->translation(), naive_->rotation());
  }
}

void Trainer::build_optimizer() {
  params_ = model_.siamese->parameters();
  for (const torch::Tensor& p : loss_->parameters()) params_.push_back(p);
  adam_ = std::make_unique<torch::optim::Adam>(
      params_, torch::optim::AdamOptions(job_.train.lr)
                   .weight_decay(job_.train.weight_decay)
                   .betas({job_.train.adam_beta1, job_.train.adam_beta2}));
}

void Trainer::build_loaders() {
  LoaderOptions loader = job_.loader;
  loader.seed = job_.train.seed;
  loader.rank = rank_;
  loader.world_size = world_;
  if (world_ > 1) loader.even_shards = true;  // every rank runs the same number of steps
  loader.check();
  loader_ = std::make_unique<PairLoader>(job_.train_pairs, loader);
  const int64_t batches = static_cast<int64_t>(loader_->batches_per_epoch());
  if (batches == 0) {
    throw InputError(str_cat(job_.train_pairs->size(), " training pairs make no batch of ",
                             loader.batch_size, " on ", world_,
                             " process(es) (loader.drop_last is set): lower loader.batch_size"));
  }
  steps_per_epoch_ = batches;
  if (job_.train.steps_per_epoch > 0) {
    if (job_.train.steps_per_epoch > batches) {
      spdlog::warn(
          "train.steps_per_epoch {} exceeds the {} batches of a pass over the training "
          "pairs; an epoch is one pass",
          job_.train.steps_per_epoch, batches);
    }
    steps_per_epoch_ = std::min<int64_t>(job_.train.steps_per_epoch, batches);
  }
  total_steps_ = steps_per_epoch_ * job_.train.epochs;

  if (job_.validation_pairs && job_.validation_pairs->size() > 0) {
    LoaderOptions validation = job_.loader;
    validation.shuffle = false;
    validation.drop_last = false;
    validation.even_shards = false;
    validation.rank = rank_;
    validation.world_size = world_;
    validation_loader_ = std::make_unique<PairLoader>(job_.validation_pairs, validation);
  }
}

void Trainer::write_run_files() {
  write_text_atomic(path(kRunConfigFile), job_.config_yaml);
  save_model(path(kNaiveCheckpointFile), naive_model_);
  for (size_t i = 0; i < job_.scenes.size(); ++i) {
    save_model(path(scene_naive_file(job_.scenes[i].name).c_str()), scene_naive_[i]);
  }
  if (!job_.scenes.empty()) {
    scene_log_ = std::make_unique<CsvLog>(path(kSceneLogFile), kSceneHeader);
    scene_log_->open(control_.resume, state_.step, 1);
  }
  step_log_ = std::make_unique<CsvLog>(path(kStepLogFile), kStepHeader);
  epoch_log_ = std::make_unique<CsvLog>(path(kEpochLogFile), kEpochHeader);
  step_log_->open(control_.resume, state_.step, 0);
  epoch_log_->open(control_.resume, state_.step, 1);
}

void Trainer::save_checkpoint(const std::string& file) {
  if (!is_writer()) return;
  torch::serialize::OutputArchive archive;
  write_model(archive, model_);
  torch::serialize::OutputArchive loss_archive;
  write_state(loss_archive, *loss_);
  archive.write("loss", loss_archive);
  torch::serialize::OutputArchive optimizer_archive;
  adam_->save(optimizer_archive);
  archive.write("optimizer", optimizer_archive);
  TrainerRunInfo run;
  run.steps_per_epoch = steps_per_epoch_;
  run.world_size = world_;
  run.config_hash = hash_;
  write_trainer_entry(archive, state_, run);
  write_rng_entry(archive);
  save_archive(archive, file);
}

void Trainer::resume_from(const std::string& file) {
  torch::serialize::InputArchive archive = open_archive(file);
  TrainerRunInfo stored;
  const TrainerState state = read_trainer_entry(archive, file, &stored);
  if (stored.config_hash != hash_ && !control_.force) {
    throw InputError(str_cat(file,
                             ": the checkpoint was written with another configuration "
                             "(hash ",
                             stored.config_hash, ", now ", hash_,
                             "); resuming with a changed configuration needs --force"));
  }
  if (stored.world_size != world_ && !control_.force) {
    throw InputError(str_cat(file, ": the run was trained on ", stored.world_size,
                             " process(es), this one has ", world_,
                             " (the data order per step would differ); use --force to continue "
                             "anyway"));
  }
  read_model_state(archive, model_, file);
  torch::serialize::InputArchive loss_archive;
  archive.read("loss", loss_archive);
  read_state(loss_archive, *loss_, file + " (loss)");
  torch::serialize::InputArchive optimizer_archive;
  archive.read("optimizer", optimizer_archive);
  try {
    adam_->load(optimizer_archive);
  } catch (const c10::Error& e) {
    throw InputError(str_cat(file, ": the optimizer state does not match the model (",
                             e.what_without_backtrace(), ")"));
  }
  state_ = state;
  if (stored.steps_per_epoch != steps_per_epoch_ && state_.batch > 0) {
    spdlog::warn(
        "{}: the epoch had {} steps, it now has {}; the current epoch continues at batch {}", file,
        stored.steps_per_epoch, steps_per_epoch_, state_.batch);
  }
  read_rng_entry(archive, file, /*allow_missing=*/control_.force);
  saved_step_ = state_.step;
  if (is_writer()) {
    spdlog::info("resuming {} at step {} (epoch {}, batch {} of {})", job_.run_dir, state_.step,
                 state_.epoch + 1, state_.batch, steps_per_epoch_);
  }
}

void Trainer::set_training(bool training) {
  model_.siamese->train(training);
  // Validation in float, as rpr eval runs the model.
  model_.siamese->backbone()->set_compute_dtype(training ? backbone_dtype_ : torch::kFloat);
  if (training && job_.train.freeze_batchnorm) {
    for (const auto& module : model_.siamese->modules()) {
      if (module->as<torch::nn::BatchNorm2d>() != nullptr) module->eval();
    }
  }
}

void Trainer::non_finite(double loss, double loss_t, double loss_q) const {
  const std::string last = path(kLastCheckpointFile);
  throw InputError(str_cat(
      "step ", state_.step + 1, " (epoch ", state_.epoch + 1,
      "): the loss is not finite (L = ", csv_number(loss), ", L_t = ", csv_number(loss_t),
      ", L_q = ", csv_number(loss_q), "); training stopped. ",
      saved_step_ >= 0 ? str_cat("The last good checkpoint is ", last, " (step ", saved_step_, ")")
                       : std::string("No checkpoint was written yet"),
      ". Lower train.lr, check the labels of the pair file, or resume with --resume ",
      job_.run_dir));
}

// Averages the gradients and the step's losses over the ranks and ORs their stop votes.
void Trainer::average_over_ranks(bool want_stop, double* loss, double* loss_t, double* loss_q,
                                 bool* stop) {
  // One flat buffer: every gradient (zeros where this rank has none), then the three losses,
  // the stop votes and, per parameter, the number of ranks that have a gradient for it.
  const int64_t count = static_cast<int64_t>(params_.size());
  std::vector<torch::Tensor> pieces;
  pieces.reserve(params_.size() + 2);
  std::vector<float> has_gradient(params_.size());
  for (size_t i = 0; i < params_.size(); ++i) {
    const torch::Tensor& p = params_[i];
    has_gradient[i] = p.grad().defined() ? 1.0f : 0.0f;
    pieces.push_back(p.grad().defined() ? p.grad().reshape({-1}) : torch::zeros({p.numel()}));
  }
  pieces.push_back(torch::tensor({static_cast<float>(*loss), static_cast<float>(*loss_t),
                                  static_cast<float>(*loss_q), want_stop ? 1.0f : 0.0f}));
  pieces.push_back(torch::from_blob(has_gradient.data(), {count}, torch::kFloat32));
  torch::Tensor flat = torch::cat(pieces);
  group_->all_reduce_sum(flat);
  const float inv = 1.0f / static_cast<float>(world_);
  int64_t offset = 0;
  const float* ranks_with_gradient = flat.data_ptr<float>() + (flat.numel() - count);
  for (size_t i = 0; i < params_.size(); ++i) {
    torch::Tensor& p = params_[i];
    const int64_t n = p.numel();
    // No rank reached it: it keeps no gradient, as on one process.
    if (ranks_with_gradient[i] > 0) {
      torch::Tensor averaged = flat.narrow(0, offset, n).view(p.sizes()).mul_(inv);
      if (p.grad().defined()) {
        p.mutable_grad().copy_(averaged);
      } else {
        p.mutable_grad() = averaged.clone();
      }
    }
    offset += n;
  }
  const torch::Tensor extras = flat.narrow(0, offset, 4);
  *loss = extras[0].item<double>() * inv;
  *loss_t = extras[1].item<double>() * inv;
  *loss_q = extras[2].item<double>() * inv;
  *stop = extras[3].item<double>() > 0;
}

void Trainer::step_once(const Batch& batch, bool want_stop, bool* stop) {
  const int64_t b = static_cast<int64_t>(batch.size());
  // The loader's buffers outlive the step; from_blob does not copy.
  torch::Tensor pairs =
      torch::from_blob(const_cast<float*>(batch.images.data()), batch.image_shape, torch::kFloat32);
  if (channels_last_) pairs = pairs_channels_last(pairs);
  const torch::Tensor labels =
      torch::from_blob(const_cast<float*>(batch.labels.data()), {b, kPoseValues}, torch::kFloat32);
  const torch::Tensor t_true = labels.slice(1, 0, 3);
  const torch::Tensor q_true = labels.slice(1, 3, 7);

  const double lr =
      scheduled_lr(job_.train, state_.step, static_cast<int>(state_.epoch), total_steps_);
  for (auto& group : adam_->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }
  last_lr_ = lr;

  // Gradients start undefined every step (libtorch 1.13's zero_grad() keeps them as zeros), so
  // a parameter the step's loss does not reach, such as the retrieval descriptor's head and the
  // stages after correlation_stage with the correlation decoder, has none and Adam leaves it as
  // it is, weight decay included, on one process as on several.
  for (torch::Tensor& p : params_) p.mutable_grad().reset();
  const PosePrediction prediction = model_.siamese->forward(pairs);
  LossOutput out = loss_->forward(prediction, t_true, q_true);
  out.total.backward();

  double loss = out.total.item<double>();
  double loss_t = out.translation.item<double>();
  double loss_q = out.rotation.item<double>();
  *stop = want_stop;
  if (group_) average_over_ranks(want_stop, &loss, &loss_t, &loss_q, stop);
  if (!std::isfinite(loss) || !std::isfinite(loss_t) || !std::isfinite(loss_q)) {
    non_finite(loss, loss_t, loss_q);
  }
  adam_->step();

  ++state_.step;
  ++state_.batch;
  state_.epoch_loss += loss;
  state_.epoch_loss_t += loss_t;
  state_.epoch_loss_q += loss_q;
  ++state_.epoch_steps;
  window_loss_ += loss;
  window_loss_t_ += loss_t;
  window_loss_q_ += loss_q;
  ++window_steps_;
  if (control_.on_step) control_.on_step({state_.step, static_cast<int>(state_.epoch), loss});

  if (state_.step % job_.train.log_every == 0 && window_steps_ > 0) log_window(b, lr);
}

// Writes the step log row (and log line) of the window of steps that ends here, and restarts it.
void Trainer::log_window(int64_t b, double lr) {
  const double seconds = seconds_since(window_start_);
  const double rate = seconds > 0 ? window_steps_ * b * world_ / seconds : 0.0;
  const double n = static_cast<double>(window_steps_);
  const double alpha = loss_->alpha().item<double>();
  const double beta = loss_->beta().item<double>();
  if (is_writer()) {
    step_log_->append(str_cat(state_.step, ",", state_.epoch + 1, ",", csv_number(window_loss_ / n),
                              ",", csv_number(window_loss_t_ / n), ",",
                              csv_number(window_loss_q_ / n), ",", csv_number(alpha), ",",
                              csv_number(beta), ",", csv_number(lr), ",", csv_number(rate)));
    spdlog::info(
        "epoch {}/{} step {}/{}: loss {:.4f} (L_t {:.4f} m, L_q {:.4f}, alpha {:.3f}, "
        "beta {:.3f}), lr {:.3g}, {:.1f} pairs/s, ETA {}",
        state_.epoch + 1, job_.train.epochs, state_.step, total_steps_, window_loss_ / n,
        window_loss_t_ / n, window_loss_q_ / n, alpha, beta, lr, rate,
        Progress::format_duration(rate > 0 ? (total_steps_ - state_.step) * b * world_ / rate
                                           : NAN));
  }
  window_loss_ = window_loss_t_ = window_loss_q_ = 0;
  window_steps_ = 0;
  window_start_ = Clock::now();
}

ValidationResult Trainer::validate() {
  torch::NoGradGuard no_grad;
  set_training(false);
  const size_t n = job_.validation_pairs->size();
  // Rows: the pose codec layout (data/pose_codec.h) of each pair's prediction, filled by the rank
  // that evaluated it and summed over the ranks (the others hold zeros).
  torch::Tensor predicted = torch::zeros({static_cast<int64_t>(n), kPoseValues});
  torch::Tensor truth = torch::zeros({static_cast<int64_t>(n), kPoseValues});
  validation_loader_->start_epoch(0);
  while (std::optional<Batch> batch = validation_loader_->next()) {
    const int64_t b = static_cast<int64_t>(batch->size());
    torch::Tensor pairs =
        torch::from_blob(batch->images.data(), batch->image_shape, torch::kFloat32);
    if (channels_last_) pairs = pairs_channels_last(pairs);
    const PosePrediction prediction = model_.siamese->forward(pairs);
    const torch::Tensor rows =
        torch::cat({prediction.translation, normalize_quaternion(prediction.rotation)}, 1);
    const torch::Tensor labels =
        torch::from_blob(batch->labels.data(), {b, kPoseValues}, torch::kFloat32);
    const torch::Tensor index =
        torch::from_blob(batch->indices.data(), {b}, torch::kInt32).to(torch::kLong);
    predicted.index_copy_(0, index, rows);
    truth.index_copy_(0, index, labels);
  }
  if (group_) {
    group_->all_reduce_sum(predicted);
    group_->all_reduce_sum(truth);
  }
  set_training(true);

  std::vector<Rigid3> truth_poses(n);
  std::vector<Rigid3> predicted_poses(n);
  const float* p = predicted.data_ptr<float>();
  const float* t = truth.data_ptr<float>();
  for (size_t i = 0; i < n; ++i) {
    truth_poses[i] = decode_pose(t + i * kPoseValues);
    predicted_poses[i] = decode_pose(p + i * kPoseValues);
  }
  const MetricReport report = compute_metrics(truth_poses, predicted_poses, naive_prediction_);
  ValidationResult result;
  for (size_t s = 0; s < job_.scenes.size(); ++s) {
    const SceneRange& scene = job_.scenes[s];
    ValidationResult::Scene row;
    row.name = scene.name;
    row.pairs = scene.validation_end - scene.validation_begin;
    if (row.pairs > 0) {
      const auto from = static_cast<std::ptrdiff_t>(scene.validation_begin);
      const auto to = static_cast<std::ptrdiff_t>(scene.validation_end);
      const MetricReport own = compute_metrics(
          std::vector<Rigid3>(truth_poses.begin() + from, truth_poses.begin() + to),
          std::vector<Rigid3>(predicted_poses.begin() + from, predicted_poses.begin() + to),
          scene_prediction_[s]);
      row.median_t = own.median_t;
      row.median_r = own.median_r;
      row.mase_t = own.translation.mase_l1;
      row.mase_r = own.rotation.mase_l1;
    }
    result.scenes.push_back(row);
  }
  result.pairs = n;
  result.median_t = report.median_t;
  result.median_r = report.median_r;
  result.mase_t = report.translation.mase_l1;
  result.mase_r = report.rotation.mase_l1;
  result.mase_t_l2 = report.translation.mase_l2;
  result.mase_r_l2 = report.rotation.mase_l2;
  return result;
}

void Trainer::end_epoch(TrainSummary* summary) {
  EpochRecord record;
  record.epoch = static_cast<int>(state_.epoch + 1);
  record.step = state_.step;
  const double n = std::max<double>(1.0, static_cast<double>(state_.epoch_steps));
  record.loss = state_.epoch_loss / n;
  record.loss_t = state_.epoch_loss_t / n;
  record.loss_q = state_.epoch_loss_q / n;
  record.alpha = loss_->alpha().item<double>();
  record.beta = loss_->beta().item<double>();
  record.lr = last_lr_;
  record.seconds = state_.epoch_seconds;
  const bool last_epoch = state_.epoch + 1 == job_.train.epochs;
  const int every = std::max(1, job_.validation_every_epochs);
  if (validation_loader_ && (record.epoch % every == 0 || last_epoch)) {
    record.validated = true;
    record.validation = validate();
  }

  // The epoch is over: the state a checkpoint stores from here on is "next epoch, batch 0".
  ++state_.epoch;
  state_.batch = 0;
  state_.epoch_loss = state_.epoch_loss_t = state_.epoch_loss_q = 0;
  state_.epoch_steps = 0;
  state_.epoch_seconds = 0;
  bool new_best = false;
  if (record.validated && record.validation.score() < state_.best_score) {
    state_.best_score = record.validation.score();
    state_.best_epoch = record.epoch;
    new_best = true;
  }

  if (is_writer()) {
    const ValidationResult& v = record.validation;
    epoch_log_->append(str_cat(
        record.epoch, ",", record.step, ",", csv_number(record.loss), ",",
        csv_number(record.loss_t), ",", csv_number(record.loss_q), ",", csv_number(record.alpha),
        ",", csv_number(record.beta), ",", csv_number(record.lr), ",",
        record.validated
            ? str_cat(v.pairs, ",", csv_number(v.median_t), ",", csv_number(v.median_r), ",",
                      csv_number(v.mase_t), ",", csv_number(v.mase_r), ",", csv_number(v.mase_t_l2),
                      ",", csv_number(v.mase_r_l2))
            : std::string(",,,,,,"),
        ",", csv_number(record.seconds)));
    if (record.validated && scene_log_) {
      for (const ValidationResult::Scene& row : v.scenes) {
        if (row.pairs == 0) {  // no held-out query paired with its training frames: no numbers
          scene_log_->append(str_cat(record.epoch, ",", record.step, ",", row.name, ",0,,,,"));
          spdlog::info("  scene {}: no validation pairs", row.name);
          continue;
        }
        scene_log_->append(str_cat(record.epoch, ",", record.step, ",", row.name, ",", row.pairs,
                                   ",", csv_number(row.median_t), ",", csv_number(row.median_r),
                                   ",", csv_number(row.mase_t), ",", csv_number(row.mase_r)));
        spdlog::info(
            "  scene {}: {} validation pairs, median {:.3f} m, {:.2f} deg, MASE t {:.3f}, "
            "MASE R {:.3f} (vs its own naive model)",
            row.name, row.pairs, row.median_t, row.median_r, row.mase_t, row.mase_r);
      }
    }
    if (record.validated) {
      spdlog::info(
          "epoch {}/{}: train loss {:.4f} (L_t {:.4f} m, L_q {:.4f}); validation on {} "
          "pairs: median {:.3f} m, {:.2f} deg, MASE t {:.3f}, MASE R {:.3f}{}",
          record.epoch, job_.train.epochs, record.loss, record.loss_t, record.loss_q, v.pairs,
          v.median_t, v.median_r, v.mase_t, v.mase_r, new_best ? " (best)" : "");
    } else {
      spdlog::info("epoch {}/{}: train loss {:.4f} (L_t {:.4f} m, L_q {:.4f})", record.epoch,
                   job_.train.epochs, record.loss, record.loss_t, record.loss_q);
    }
    if (new_best) {
      save_checkpoint(path(kBestCheckpointFile));
      summary->best_checkpoint = path(kBestCheckpointFile);
    }
    if (record.epoch % job_.train.checkpoint_every_epochs == 0 || last_epoch) {
      save_checkpoint(path(kLastCheckpointFile));
      saved_step_ = state_.step;
      if (job_.train.keep_epoch_checkpoints) {
        char name[32];
        std::snprintf(name, sizeof(name), "checkpoints/epoch_%04d.pt", record.epoch);
        save_checkpoint(path(name));
      }
    }
  }
  summary->epochs.push_back(record);
}

TrainSummary Trainer::run() {
  const auto start = Clock::now();
  setup();
  TrainSummary summary;
  summary.resumed_from = control_.resume ? state_.step : -1;
  summary.last_checkpoint = path(kLastCheckpointFile);
  if (is_file(path(kBestCheckpointFile))) summary.best_checkpoint = path(kBestCheckpointFile);
  set_training(true);
  const int64_t first_step = state_.step;
  window_start_ = Clock::now();
  bool stopped = false;
  while (state_.epoch < job_.train.epochs && !stopped) {
    const auto epoch_start = Clock::now();
    const double epoch_seconds_before = state_.epoch_seconds;
    loader_->start_epoch(static_cast<uint64_t>(state_.epoch), static_cast<size_t>(state_.batch));
    Progress progress(str_cat("epoch ", state_.epoch + 1, "/", job_.train.epochs),
                      static_cast<uint64_t>(steps_per_epoch_), control_.progress && is_writer());
    progress.add(static_cast<uint64_t>(state_.batch));
    while (state_.batch < steps_per_epoch_) {
      std::optional<Batch> batch = loader_->next();
      if (!batch) break;
      const bool want_stop =
          (control_.stop_after_steps > 0 && state_.step + 1 >= control_.stop_after_steps) ||
          (control_.stop_requested != nullptr && control_.stop_requested->load());
      step_once(*batch, want_stop, &stopped);
      state_.epoch_seconds = epoch_seconds_before + seconds_since(epoch_start);
      char note[96];
      std::snprintf(note, sizeof note, "step %lld/%lld, loss %.4f",
                    static_cast<long long>(state_.step), static_cast<long long>(total_steps_),
                    state_.epoch_steps > 0 ? state_.epoch_loss / state_.epoch_steps : 0.0);
      progress.set_note(note);
      progress.add(1);
      if (job_.train.checkpoint_every_steps > 0 &&
          state_.step % job_.train.checkpoint_every_steps == 0 && !stopped) {
        save_checkpoint(path(kLastCheckpointFile));
        saved_step_ = state_.step;
      }
      if (stopped) break;
    }
    progress.finish();
    if (stopped && state_.batch < steps_per_epoch_) break;
    end_epoch(&summary);
  }
  if (saved_step_ != state_.step) {
    save_checkpoint(path(kLastCheckpointFile));
    saved_step_ = state_.step;
  }
  if (group_) group_->barrier();
  summary.finished = state_.epoch >= job_.train.epochs;
  summary.steps = state_.step;
  summary.best_score = state_.best_score;
  summary.seconds = seconds_since(start);
  const double pairs =
      static_cast<double>(state_.step - first_step) * job_.loader.batch_size * world_;
  summary.pairs_per_second = summary.seconds > 0 ? pairs / summary.seconds : 0.0;
  if (stopped && is_writer()) {
    spdlog::info("stopped at step {} (epoch {}); checkpoint {}; continue with --resume {}",
                 state_.step, state_.epoch + 1, summary.last_checkpoint, job_.run_dir);
  }
  return summary;
}

}  // namespace

std::string scene_naive_file(const std::string& scene) { return "naive_" + scene + ".pt"; }

TrainSummary train(const TrainJob& job, const TrainControl& control) {
  Trainer trainer(job, control);
  return trainer.run();
}

}  // namespace rpr
