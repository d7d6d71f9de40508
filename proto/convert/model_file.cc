#include "proto/convert/model_file.h"

#include "absl/strings/str_cat.h"
#include "core/data/container_file.h"
#include "mirage/model/v1/model.pb.h"

namespace mirage::proto_convert {
namespace {

namespace pb = ::mirage::model::v1;

constexpr uint32_t kModelFormatVersion = 1;
constexpr const char* kGoalEncoding = "unit_vector_robot_frame";

absl::Status Named(absl::string_view name, absl::StatusCode code, absl::string_view message) {
  return absl::Status(code, absl::StrCat(name, ": ", message));
}

template <typename Repeated>
Eigen::VectorXf ToVector(const Repeated& r) {
  Eigen::VectorXf v(r.size());
  for (int i = 0; i < r.size(); ++i) v(i) = r.Get(i);
  return v;
}

template <typename Repeated>
void FromVector(const Eigen::VectorXf& v, Repeated* r) {
  r->Reserve(static_cast<int>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) r->Add(v(i));
}

// The payload's format version and goal encoding, which this code must understand.
absl::Status CheckHeader(absl::string_view name, const pb::Model& m) {
  if (m.format_version() != kModelFormatVersion) {
    return Named(name, absl::StatusCode::kInvalidArgument,
                 absl::StrCat("model format version ", m.format_version(), " is not supported"));
  }
  if (m.input().goal_encoding() != kGoalEncoding) {
    return Named(name, absl::StatusCode::kInvalidArgument,
                 absl::StrCat("unknown goal encoding '", m.input().goal_encoding(), "'"));
  }
  return absl::OkStatus();
}

// The network's architecture, each layer checked against its fan-in, activation and sizes.
absl::StatusOr<nn::Architecture> DecodeArchitecture(absl::string_view name, const pb::Model& m,
                                                    int inputs) {
  nn::Architecture arch;
  arch.inputs = inputs;
  arch.leaky_slope = m.leaky_slope();
  arch.layers.clear();
  int fan_in = arch.inputs;
  for (int i = 0; i < m.layers_size(); ++i) {
    const pb::DenseLayer& layer = m.layers(i);
    if (layer.inputs() != fan_in || layer.units() < 1 || layer.units() > 4096) {
      return Named(name, absl::StatusCode::kInvalidArgument,
                   absl::StrCat("layer ", i, " is ", layer.units(), "x", layer.inputs(),
                                ", expected inputs ", fan_in));
    }
    if (layer.activation() < pb::IDENTITY || layer.activation() > pb::TANH) {
      return Named(name, absl::StatusCode::kInvalidArgument,
                   absl::StrCat("layer ", i, " has unknown activation"));
    }
    if (layer.weights_size() != layer.units() * layer.inputs() ||
        layer.biases_size() != layer.units()) {
      return Named(
          name, absl::StatusCode::kInvalidArgument,
          absl::StrCat("layer ", i, " has ", layer.weights_size(), " weights and ",
                       layer.biases_size(), " biases for ", layer.units(), "x", layer.inputs()));
    }
    arch.layers.push_back({layer.units(), static_cast<nn::Activation>(layer.activation())});
    fan_in = layer.units();
  }
  if (absl::Status s = arch.Validate(); !s.ok()) {
    return Named(name, absl::StatusCode::kInvalidArgument, s.message());
  }
  return arch;
}

// Every layer's weights (row-major in the payload) and biases, into 'mlp' (sized to match).
void CopyWeights(const pb::Model& m, nn::Mlp* mlp) {
  for (int i = 0; i < m.layers_size(); ++i) {
    const pb::DenseLayer& layer = m.layers(i);
    Eigen::MatrixXf& w = mlp->weights()[i];
    for (int r = 0; r < layer.units(); ++r) {
      for (int c = 0; c < layer.inputs(); ++c) w(r, c) = layer.weights(r * layer.inputs() + c);
    }
    mlp->biases()[i] = ToVector(layer.biases());
  }
}

// The training provenance; InvalidArgument for an unknown technique.
absl::Status DecodeProvenance(absl::string_view name, const pb::Provenance& q, nn::Provenance* p) {
  p->technique = q.technique() == "most-constrained" ? data::Technique::kMostConstrained
                                                     : data::Technique::kMinimal;
  if (q.technique() != "most-constrained" && q.technique() != "minimal") {
    return Named(name, absl::StatusCode::kInvalidArgument,
                 absl::StrCat("unknown technique '", q.technique(), "'"));
  }
  p->dataset = q.dataset();
  p->samples = q.samples();
  p->seed = q.seed();
  p->epochs = q.epochs();
  p->best_epoch = q.best_epoch();
  p->train_loss = q.train_loss();
  p->val_loss = q.val_loss();
  p->train_seconds = q.train_seconds();
  p->threads = q.threads();
  p->train_samples = q.train_samples();
  p->val_samples = q.val_samples();
  p->code_version = q.code_version();
  return absl::OkStatus();
}

}  // namespace

std::string EncodeModelPayload(const nn::Model& model) {
  pb::Model m;
  m.set_format_version(kModelFormatVersion);
  m.set_name(model.name);
  const geometry::LidarSpec& l = model.encoding.lidar;
  pb::LidarLayout* lidar = m.mutable_input()->mutable_lidar();
  lidar->set_beams(l.beams);
  lidar->set_angle_min(l.angle_min);
  lidar->set_angle_increment(l.angle_increment);
  lidar->set_range_min(l.range_min);
  lidar->set_range_max(l.range_max);
  lidar->set_mount_x(l.mount.x);
  lidar->set_mount_y(l.mount.y);
  lidar->set_mount_yaw(l.mount.yaw);
  m.mutable_input()->set_goal_encoding(kGoalEncoding);
  m.mutable_input()->set_use_velocity(model.encoding.use_velocity);
  const nn::Architecture& arch = model.mlp.architecture();
  m.set_leaky_slope(arch.leaky_slope);
  for (size_t i = 0; i < arch.layers.size(); ++i) {
    pb::DenseLayer* layer = m.add_layers();
    const Eigen::MatrixXf& w = model.mlp.weights()[i];
    layer->set_units(static_cast<int32_t>(w.rows()));
    layer->set_inputs(static_cast<int32_t>(w.cols()));
    layer->set_activation(static_cast<pb::Activation>(arch.layers[i].activation));
    layer->mutable_weights()->Reserve(static_cast<int>(w.size()));
    for (Eigen::Index r = 0; r < w.rows(); ++r) {
      for (Eigen::Index c = 0; c < w.cols(); ++c) layer->add_weights(w(r, c));
    }
    FromVector(model.mlp.biases()[i], layer->mutable_biases());
  }
  pb::Normalization* n = m.mutable_normalization();
  FromVector(model.input_mean, n->mutable_input_mean());
  FromVector(model.input_std, n->mutable_input_std());
  FromVector(model.output_mean, n->mutable_output_mean());
  FromVector(model.output_std, n->mutable_output_std());
  const nn::Provenance& p = model.provenance;
  pb::Provenance* q = m.mutable_provenance();
  q->set_technique(data::TechniqueName(p.technique));
  q->set_dataset(p.dataset);
  q->set_samples(p.samples);
  q->set_seed(p.seed);
  q->set_epochs(p.epochs);
  q->set_best_epoch(p.best_epoch);
  q->set_train_loss(p.train_loss);
  q->set_val_loss(p.val_loss);
  q->set_train_seconds(p.train_seconds);
  q->set_threads(p.threads);
  q->set_train_samples(p.train_samples);
  q->set_val_samples(p.val_samples);
  q->set_code_version(p.code_version);
  return m.SerializeAsString();
}

// Parse, header, input encoding, architecture, weights, normalisation, provenance, then the
// whole model's validation.
absl::StatusOr<nn::Model> DecodeModelPayload(absl::string_view name, absl::string_view payload) {
  pb::Model m;
  if (!m.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
    return Named(name, absl::StatusCode::kDataLoss, "model payload does not parse");
  }
  if (absl::Status s = CheckHeader(name, m); !s.ok()) return s;
  nn::Model model;
  model.name = m.name();
  const pb::LidarLayout& l = m.input().lidar();
  model.encoding.lidar = {l.beams(),     l.angle_min(), l.angle_increment(),
                          l.range_min(), l.range_max(), {l.mount_x(), l.mount_y(), l.mount_yaw()}};
  model.encoding.use_velocity = m.input().use_velocity();
  absl::StatusOr<nn::Architecture> arch = DecodeArchitecture(name, m, model.encoding.size());
  if (!arch.ok()) return arch.status();
  model.mlp = nn::Mlp(*arch);
  CopyWeights(m, &model.mlp);
  const pb::Normalization& n = m.normalization();
  model.input_mean = ToVector(n.input_mean());
  model.input_std = ToVector(n.input_std());
  model.output_mean = ToVector(n.output_mean());
  model.output_std = ToVector(n.output_std());
  if (absl::Status s = DecodeProvenance(name, m.provenance(), &model.provenance); !s.ok()) {
    return s;
  }
  if (absl::Status s = model.Validate(); !s.ok()) {
    return Named(name, absl::StatusCode::kInvalidArgument, s.message());
  }
  return model;
}

absl::Status WriteModelFile(const std::string& path, const nn::Model& model) {
  if (absl::Status s = model.Validate(); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("not writing ", path, ": ", s.message()));
  }
  return data::WriteContainerFile(path, data::FileKind::kModel, EncodeModelPayload(model));
}

absl::StatusOr<nn::Model> ReadModelFile(const std::string& path) {
  std::string payload;
  if (absl::Status s = data::ReadContainerFile(path, data::FileKind::kModel, &payload); !s.ok()) {
    return s;
  }
  return DecodeModelPayload(path, payload);
}

}  // namespace mirage::proto_convert
