#include "proto/convert/pipeline_config.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include "absl/strings/str_cat.h"
#include "core/common/atomic_file.h"
#include "mirage/config/v1/pipeline.pb.h"

namespace mirage::proto_convert {
namespace {

namespace pb = ::mirage::config::v1;

// Collects the first parse error with its position.
class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    if (message_.empty()) message_ = absl::StrCat(line + 1, ":", column + 1, ": ", message);
  }
  const std::string& message() const { return message_; }

 private:
  std::string message_;
};

// Copies an optional proto field onto a core value when present.
#define MIRAGE_APPLY(msg, field, target) \
  if ((msg).has_##field()) (target) = (msg).field()

void ApplyFootprint(const pb::FootprintConfig& m, geometry::Footprint* f) {
  MIRAGE_APPLY(m, length, f->length);
  MIRAGE_APPLY(m, width, f->width);
  MIRAGE_APPLY(m, padding, f->padding);
  MIRAGE_APPLY(m, centre_offset_x, f->centre_offset_x);
}

void ApplyLimits(const pb::LimitsConfig& m, robot::Limits* l) {
  MIRAGE_APPLY(m, v_min, l->v_min);
  MIRAGE_APPLY(m, v_max, l->v_max);
  MIRAGE_APPLY(m, w_max, l->w_max);
  MIRAGE_APPLY(m, linear_accel, l->linear_accel);
  MIRAGE_APPLY(m, angular_accel, l->angular_accel);
}

void ApplyLidar(const pb::LidarConfig& m, geometry::LidarSpec* l) {
  MIRAGE_APPLY(m, beams, l->beams);
  MIRAGE_APPLY(m, angle_min, l->angle_min);
  MIRAGE_APPLY(m, angle_increment, l->angle_increment);
  MIRAGE_APPLY(m, range_min, l->range_min);
  MIRAGE_APPLY(m, range_max, l->range_max);
  MIRAGE_APPLY(m, mount_x, l->mount.x);
  MIRAGE_APPLY(m, mount_y, l->mount.y);
  MIRAGE_APPLY(m, mount_yaw, l->mount.yaw);
}

void ApplyExploration(const pb::ExplorationConfig& m, data::ExplorationConfig* e) {
  MIRAGE_APPLY(m, v_min, e->v_min);
  MIRAGE_APPLY(m, v_max, e->v_max);
  MIRAGE_APPLY(m, w_max, e->w_max);
  MIRAGE_APPLY(m, hold_min_s, e->hold_min_s);
  MIRAGE_APPLY(m, hold_max_s, e->hold_max_s);
  MIRAGE_APPLY(m, command_linear_accel, e->command_linear_accel);
  MIRAGE_APPLY(m, command_angular_accel, e->command_angular_accel);
  MIRAGE_APPLY(m, rate_hz, e->rate_hz);
  MIRAGE_APPLY(m, duration_s, e->duration_s);
}

void ApplyHallucination(const pb::HallucinationConfig& m, hallucination::HallucinationConfig* h) {
  const pb::PlanConfig& p = m.plan();
  MIRAGE_APPLY(p, horizon_s, h->plan.horizon_s);
  MIRAGE_APPLY(p, horizon_length_m, h->plan.horizon_length_m);
  MIRAGE_APPLY(p, pose_spacing_m, h->plan.pose_spacing_m);
  MIRAGE_APPLY(p, yaw_spacing_rad, h->plan.yaw_spacing_rad);
  const pb::MinimalConfig& n = m.minimal();
  MIRAGE_APPLY(n, triple_half_span_m, h->minimal.triple_half_span_m);
  MIRAGE_APPLY(n, triple_stride_m, h->minimal.triple_stride_m);
  MIRAGE_APPLY(n, straight_tolerance_m, h->minimal.straight_tolerance_m);
  MIRAGE_APPLY(n, point_radius_m, h->minimal.point_radius_m);
  MIRAGE_APPLY(n, multiscale, h->minimal.multiscale);
  const pb::SamplerConfig& s = m.sampler();
  MIRAGE_APPLY(s, min_run_beams, h->sampler.min_run_beams);
  MIRAGE_APPLY(s, max_run_beams, h->sampler.max_run_beams);
  MIRAGE_APPLY(s, free_probability, h->sampler.free_probability);
  MIRAGE_APPLY(s, clearance_time_s, h->sampler.clearance_time_s);
  MIRAGE_APPLY(s, clearance_cone_rad, h->sampler.clearance_cone_rad);
  MIRAGE_APPLY(m, sample_stride, h->sample_stride);
  MIRAGE_APPLY(m, scans_per_sample, h->scans_per_sample);
  MIRAGE_APPLY(m, flip, h->flip);
  MIRAGE_APPLY(m, local_goal_distance_m, h->local_goal_distance_m);
}

void ApplyTrain(const pb::TrainConfig& m, nn::TrainConfig* t) {
  if (m.hidden_size() > 0) t->hidden.assign(m.hidden().begin(), m.hidden().end());
  MIRAGE_APPLY(m, leaky_slope, t->leaky_slope);
  MIRAGE_APPLY(m, use_velocity, t->use_velocity);
  MIRAGE_APPLY(m, batch_size, t->batch_size);
  MIRAGE_APPLY(m, learning_rate, t->learning_rate);
  MIRAGE_APPLY(m, lr_decay, t->lr_decay);
  MIRAGE_APPLY(m, lr_patience, t->lr_patience);
  MIRAGE_APPLY(m, min_learning_rate, t->min_learning_rate);
  MIRAGE_APPLY(m, max_epochs, t->max_epochs);
  MIRAGE_APPLY(m, early_stop_patience, t->early_stop_patience);
  MIRAGE_APPLY(m, val_fraction, t->val_fraction);
  MIRAGE_APPLY(m, val_block_records, t->val_block_records);
  MIRAGE_APPLY(m, range_noise_m, t->range_noise_m);
}

#undef MIRAGE_APPLY

absl::Status Invalid(absl::string_view name, absl::string_view message) {
  return absl::InvalidArgumentError(absl::StrCat(name, ": ", message));
}

}  // namespace

absl::StatusOr<PipelineSettings> ParsePipelineConfig(absl::string_view text, absl::string_view name,
                                                     const PipelineSettings& defaults) {
  pb::PipelineConfig config;
  google::protobuf::TextFormat::Parser parser;
  FirstError errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(std::string(text), &config)) {
    return Invalid(name, errors.message().empty() ? "cannot parse" : errors.message());
  }
  PipelineSettings s = defaults;
  ApplyFootprint(config.robot().footprint(), &s.hallucination.footprint);
  ApplyLimits(config.robot().limits(), &s.exploration.limits);
  ApplyLidar(config.lidar(), &s.hallucination.lidar);
  ApplyExploration(config.exploration(), &s.exploration);
  ApplyHallucination(config.hallucination(), &s.hallucination);
  ApplyTrain(config.train(), &s.train);
  if (absl::Status st = s.exploration.Validate(); !st.ok()) return Invalid(name, st.message());
  if (absl::Status st = s.hallucination.Validate(); !st.ok()) return Invalid(name, st.message());
  if (absl::Status st = s.train.Validate(); !st.ok()) return Invalid(name, st.message());
  return s;
}

absl::StatusOr<PipelineSettings> LoadPipelineConfig(const std::string& path,
                                                    const PipelineSettings& defaults) {
  if (path.empty()) return ParsePipelineConfig("", "built-in defaults", defaults);
  absl::StatusOr<std::string> text = common::ReadFile(path);
  if (!text.ok()) return text.status();
  return ParsePipelineConfig(*text, path, defaults);
}

}  // namespace mirage::proto_convert
