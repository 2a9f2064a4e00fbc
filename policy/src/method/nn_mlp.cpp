// Eigen evaluator and JSON form of MlpSpec (isim_nn: no LibTorch).
#include <cmath>

#include <nlohmann/json.hpp>

#include "isim/policy/method/mlp.hpp"
#include "isim/base/errors.hpp"

namespace isim::policy::method {

namespace {

// `source` names the file (and network) the spec came from.
[[noreturn]] void Bad(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

bool AllFinite(const Eigen::MatrixXd& m) { return m.allFinite(); }

// tanh(z) = 1 - 2 / (exp(2z) + 1), with Eigen's vectorised exp: absolute error ~1e-16 (the
// evaluator compares outputs, so relative accuracy near 0 is not needed), several times faster
// than std::tanh per element. Saturates correctly: exp overflow gives 1, underflow gives -1.
template <class Derived>
void TanhInPlace(Eigen::MatrixBase<Derived>& z) {
  z = (1.0 - 2.0 / ((2.0 * z.array()).exp() + 1.0)).matrix();
}

// `file` names the policy file, `key` the array's full key ("networks.x.layers[0].bias").
Eigen::VectorXd VecFromJson(const nlohmann::json& j, const std::string& file, const std::string& key) {
  if (!j.is_array()) Bad(file, "key '" + key + "': must be an array of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = "key '" + key + "[" + std::to_string(i) + "]': ";
    if (j[i].is_null())
      Bad(file, at + "null is not a number (JSON has no NaN or infinity: a non-finite value was written as null)");
    if (!j[i].is_number()) Bad(file, at + "must be a number");
    v(static_cast<Eigen::Index>(i)) = j[i].get<double>();
    if (!std::isfinite(v(static_cast<Eigen::Index>(i)))) Bad(file, at + "non-finite value");
  }
  return v;
}

nlohmann::json VecToJson(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

const nlohmann::json& Field(const nlohmann::json& j, const char* key, const std::string& source) {
  auto it = j.find(key);
  if (it == j.end()) Bad(source, std::string("network: missing '") + key + "'");
  return *it;
}

std::vector<std::string> NamesFromJson(const nlohmann::json& j, const std::string& source,
                                       const std::string& key) {
  if (!j.is_array()) Bad(source, "'" + key + "' must be an array of strings");
  std::vector<std::string> out;
  for (const auto& e : j) {
    if (!e.is_string()) Bad(source, "'" + key + "' must be an array of strings");
    out.push_back(e.get<std::string>());
  }
  return out;
}

}  // namespace

std::vector<int> MlpSpec::hidden_sizes() const {
  std::vector<int> h;
  for (std::size_t l = 0; l + 1 < layers.size(); ++l) h.push_back(static_cast<int>(layers[l].bias.size()));
  return h;
}

void ValidateMlpSpec(const MlpSpec& s, const std::string& source) {
  if (s.activation != "tanh") Bad(source, "unsupported activation '" + s.activation + "'");
  if (s.layers.empty()) Bad(source, "no layers");
  if (s.input_offset.size() == 0 || s.input_offset.size() != s.input_scale.size())
    Bad(source, "input normalisation sizes differ");
  if (s.output_offset.size() == 0 || s.output_offset.size() != s.output_scale.size())
    Bad(source, "output normalisation sizes differ");
  if (static_cast<int>(s.input_names.size()) != s.input_dim())
    Bad(source, "input_names has " + std::to_string(s.input_names.size()) + " entries, expected " +
                    std::to_string(s.input_dim()));
  if (static_cast<int>(s.output_names.size()) != s.output_dim())
    Bad(source, "output_names has " + std::to_string(s.output_names.size()) +
                    " entries, expected " + std::to_string(s.output_dim()));
  Eigen::Index width = s.input_dim();
  for (std::size_t l = 0; l < s.layers.size(); ++l) {
    const auto& L = s.layers[l];
    const std::string tag = "layer " + std::to_string(l);
    if (L.weight.cols() != width) Bad(source, tag + ": weight has " + std::to_string(L.weight.cols()) +
                                                 " columns, expected " + std::to_string(width));
    if (L.weight.rows() != L.bias.size() || L.bias.size() == 0)
      Bad(source, tag + ": bias size does not match weight rows");
    if (!AllFinite(L.weight) || !AllFinite(L.bias)) Bad(source, tag + ": non-finite weights");
    width = L.weight.rows();
  }
  if (width != s.output_dim()) Bad(source, "last layer has " + std::to_string(width) +
                                              " outputs, expected " + std::to_string(s.output_dim()));
  if (!AllFinite(s.input_offset) || !AllFinite(s.output_offset) ||
      !(s.input_scale.array() > 0).all() || !(s.output_scale.array() > 0).all() ||
      !AllFinite(s.input_scale) || !AllFinite(s.output_scale))
    Bad(source, "normalisation must be finite with positive scales");
}

nlohmann::json MlpSpecToJson(const MlpSpec& s) {
  nlohmann::json j;
  j["name"] = s.name;
  j["input_names"] = s.input_names;
  j["output_names"] = s.output_names;
  j["activation"] = s.activation;
  j["output_activation"] = "identity";
  j["hidden_layers"] = s.hidden_sizes();
  j["input_offset"] = VecToJson(s.input_offset);
  j["input_scale"] = VecToJson(s.input_scale);
  j["output_offset"] = VecToJson(s.output_offset);
  j["output_scale"] = VecToJson(s.output_scale);
  nlohmann::json layers = nlohmann::json::array();
  for (const auto& L : s.layers) {
    nlohmann::json w = nlohmann::json::array();
    for (Eigen::Index r = 0; r < L.weight.rows(); ++r) w.push_back(VecToJson(L.weight.row(r).transpose()));
    layers.push_back({{"in", L.weight.cols()}, {"out", L.weight.rows()}, {"weight", w},
                      {"bias", VecToJson(L.bias)}});
  }
  j["layers"] = layers;
  return j;
}

MlpSpec MlpSpecFromJson(const nlohmann::json& j, const std::string& source, const std::string& key) {
  if (!j.is_object()) Bad(source, "network: expected an object");
  MlpSpec s;
  const auto& name = Field(j, "name", source);
  if (!name.is_string()) Bad(source, "network: 'name' must be a string");
  s.name = name.get<std::string>();
  const std::string src = source + ": network '" + s.name + "'";
  const std::string k = (key.empty() ? "" : key + ".");
  s.input_names = NamesFromJson(Field(j, "input_names", src), src, "input_names");
  s.output_names = NamesFromJson(Field(j, "output_names", src), src, "output_names");
  const auto& act = Field(j, "activation", src);
  if (!act.is_string()) Bad(src, "'activation' must be a string");
  s.activation = act.get<std::string>();
  if (j.contains("output_activation") && j["output_activation"] != "identity")
    Bad(src, "unsupported output_activation");
  s.input_offset = VecFromJson(Field(j, "input_offset", src), source, k + "input_offset");
  s.input_scale = VecFromJson(Field(j, "input_scale", src), source, k + "input_scale");
  s.output_offset = VecFromJson(Field(j, "output_offset", src), source, k + "output_offset");
  s.output_scale = VecFromJson(Field(j, "output_scale", src), source, k + "output_scale");
  const auto& layers = Field(j, "layers", src);
  if (!layers.is_array()) Bad(src, "'layers' must be an array");
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const auto& Lj = layers[l];
    const std::string key = "layers[" + std::to_string(l) + "]";
    if (!Lj.is_object()) Bad(src, key + " must be an object");
    const auto& w = Field(Lj, "weight", src);
    if (!w.is_array() || w.empty()) Bad(src, key + ".weight must be a non-empty array of rows");
    MlpLayer L;
    L.bias = VecFromJson(Field(Lj, "bias", src), source, k + key + ".bias");
    const Eigen::Index rows = static_cast<Eigen::Index>(w.size());
    Eigen::Index cols = -1;
    for (Eigen::Index r = 0; r < rows; ++r) {
      Eigen::VectorXd row = VecFromJson(w[static_cast<std::size_t>(r)], source,
                                        k + key + ".weight[" + std::to_string(r) + "]");
      if (cols < 0) {
        cols = row.size();
        L.weight.resize(rows, cols);
      } else if (row.size() != cols) {
        Bad(src, key + ".weight rows differ in length");
      }
      L.weight.row(r) = row.transpose();
    }
    s.layers.push_back(std::move(L));
  }
  ValidateMlpSpec(s, src);
  return s;
}

struct MlpEvaluator::Fixed {
  static constexpr int kIn = 3, kH = 16;
  using Hidden = Eigen::Matrix<double, kH, 1>;
  Eigen::Matrix<double, kH, kIn> W0;
  Eigen::Matrix<double, kH, kH> W1, W2;
  Eigen::Matrix<double, 1, kH> W3;
  Hidden b0, b1, b2;
  double b3 = 0, out_offset = 0, out_scale = 1;
  Eigen::Matrix<double, kIn, 1> in_offset, in_scale;

  // The shape this path serves, or nullptr.
  static std::unique_ptr<Fixed> For(const MlpSpec& s) {
    if (s.input_dim() != kIn || s.output_dim() != 1 || s.layers.size() != 4) return nullptr;
    const auto& L = s.layers;
    if (L[0].weight.rows() != kH || L[1].weight.rows() != kH || L[2].weight.rows() != kH) return nullptr;
    auto f = std::make_unique<Fixed>();
    f->W0 = L[0].weight;
    f->W1 = L[1].weight;
    f->W2 = L[2].weight;
    f->W3 = L[3].weight;
    f->b0 = L[0].bias;
    f->b1 = L[1].bias;
    f->b2 = L[2].bias;
    f->b3 = L[3].bias(0);
    f->in_offset = s.input_offset;
    f->in_scale = s.input_scale;
    f->out_offset = s.output_offset(0);
    f->out_scale = s.output_scale(0);
    return f;
  }

  double Eval(const double* x) const {
    const Eigen::Matrix<double, kIn, 1> z0 =
        (Eigen::Map<const Eigen::Matrix<double, kIn, 1>>(x) - in_offset).cwiseQuotient(in_scale);
    Hidden z = W0 * z0 + b0;
    TanhInPlace(z);
    Hidden y = W1 * z + b1;
    TanhInPlace(y);
    z.noalias() = W2 * y;
    z += b2;
    TanhInPlace(z);
    return out_offset + out_scale * ((W3 * z).value() + b3);
  }
};

MlpEvaluator::MlpEvaluator(MlpSpec spec) : spec_(std::move(spec)) {
  ValidateMlpSpec(spec_, "MlpEvaluator");
  scratch_.resize(spec_.layers.size() + 1);
  scratch_[0].resize(spec_.input_dim());
  for (std::size_t l = 0; l < spec_.layers.size(); ++l) scratch_[l + 1].resize(spec_.layers[l].bias.size());
  fixed_ = Fixed::For(spec_);
}

MlpEvaluator::~MlpEvaluator() = default;
MlpEvaluator::MlpEvaluator(MlpEvaluator&&) noexcept = default;

double MlpEvaluator::Eval1(const double* x) {
  ISIM_CHECK(spec_.output_dim() == 1, "MlpEvaluator::Eval1: the network has more than one output");
  if (fixed_) return fixed_->Eval(x);
  return Eval(Eigen::Map<const Eigen::VectorXd>(x, spec_.input_dim()))(0);
}

Eigen::VectorXd MlpEvaluator::Eval(const Eigen::Ref<const Eigen::VectorXd>& x) {
  ISIM_CHECK(x.size() == spec_.input_dim(), "MlpEvaluator::Eval: wrong input size");
  scratch_[0] = (x - spec_.input_offset).cwiseQuotient(spec_.input_scale);
  const std::size_t n = spec_.layers.size();
  for (std::size_t l = 0; l < n; ++l) {
    const auto& L = spec_.layers[l];
    scratch_[l + 1].noalias() = L.weight * scratch_[l];
    scratch_[l + 1] += L.bias;
    if (l + 1 < n) TanhInPlace(scratch_[l + 1]);
  }
  return spec_.output_offset + spec_.output_scale.cwiseProduct(scratch_[n]);
}

Eigen::MatrixXd MlpEvaluator::EvalBatch(const Eigen::Ref<const Eigen::MatrixXd>& x) const {
  ISIM_CHECK(x.rows() == spec_.input_dim(), "MlpEvaluator::EvalBatch: wrong input rows");
  Eigen::MatrixXd z = (x.colwise() - spec_.input_offset).array().colwise() / spec_.input_scale.array();
  const std::size_t n = spec_.layers.size();
  for (std::size_t l = 0; l < n; ++l) {
    const auto& L = spec_.layers[l];
    Eigen::MatrixXd next = L.weight * z;
    next.colwise() += L.bias;
    if (l + 1 < n) TanhInPlace(next);
    z.swap(next);
  }
  return (z.array().colwise() * spec_.output_scale.array()).matrix().colwise() + spec_.output_offset;
}

}  // namespace isim::policy::method
