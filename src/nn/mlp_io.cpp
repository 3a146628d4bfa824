#include <fhdrl/core/error.hpp>
#include <fhdrl/io/safetensors.hpp>
#include <fhdrl/nn/mlp_io.hpp>

#include <cstdlib>
#include <sstream>

namespace fhdrl {
namespace {

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, ',')) parts.push_back(part);
  return parts;
}

std::string shape_text(const std::vector<std::int64_t>& shape) {
  std::ostringstream os;
  os << '[';
  for (std::size_t i = 0; i < shape.size(); ++i) os << (i ? "," : "") << shape[i];
  os << ']';
  return os.str();
}

const std::string& metadata_value(const std::string& path, const SafeTensors& file, const char* key) {
  const auto it = file.metadata.find(key);
  if (it == file.metadata.end()) throw FormatError(path, std::string("missing metadata '") + key + "'");
  return it->second;
}

const Tensor& tensor_with_shape(const std::string& path, const SafeTensors& file, const std::string& name,
                                const std::vector<std::int64_t>& expected) {
  const auto it = file.tensors.find(name);
  if (it == file.tensors.end()) throw FormatError(path, "missing tensor '" + name + "'");
  if (it->second.shape != expected) {
    throw FormatError(path, "tensor '" + name + "' has shape " + shape_text(it->second.shape) + ", expected " +
                                shape_text(expected) + " from " + kLayerSizesKey);
  }
  return it->second;
}

}  // namespace

void save_mlp(const Mlp& net, const std::string& path, std::map<std::string, std::string> extra_metadata) {
  for (const char* key : {kLayerSizesKey, kActivationsKey}) {
    if (extra_metadata.count(key)) throw ParameterError(std::string("extra_metadata.") + key, "is reserved for the architecture");
  }
  SafeTensors file;
  file.metadata = std::move(extra_metadata);
  std::string sizes, activations;
  for (std::size_t i = 0; i < net.layer_sizes().size(); ++i)
    sizes += (i ? "," : "") + std::to_string(net.layer_sizes()[i]);
  for (int l = 0; l < net.layer_count(); ++l)
    activations += (l ? "," : "") + activation_name(net.layer(l).activation);
  file.metadata[kLayerSizesKey] = sizes;
  file.metadata[kActivationsKey] = activations;

  for (int l = 0; l < net.layer_count(); ++l) {
    const auto& layer = net.layer(l);
    const std::string prefix = "layers." + std::to_string(l);
    Tensor weight;
    weight.shape = {layer.weight.rows(), layer.weight.cols()};
    weight.values.resize(static_cast<std::size_t>(layer.weight.size()));
    // Eigen stores column-major; the file is row-major like PyTorch.
    Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        weight.values.data(), layer.weight.rows(), layer.weight.cols()) = layer.weight;
    Tensor bias;
    bias.shape = {layer.bias.size()};
    bias.values.assign(layer.bias.data(), layer.bias.data() + layer.bias.size());
    file.tensors.emplace(prefix + ".weight", std::move(weight));
    file.tensors.emplace(prefix + ".bias", std::move(bias));
  }
  write_safetensors(path, file);
}

LoadedMlp load_mlp_with_metadata(const std::string& path) {
  SafeTensors file = read_safetensors(path);

  std::vector<int> sizes;
  const std::string& sizes_text = metadata_value(path, file, kLayerSizesKey);
  for (const auto& part : split_commas(sizes_text)) {
    char* end = nullptr;
    const long v = std::strtol(part.c_str(), &end, 10);
    if (part.empty() || end != part.c_str() + part.size() || v <= 0 || v > (1L << 24))
      throw FormatError(path, std::string(kLayerSizesKey) + " = '" + sizes_text + "' is not a list of positive integers");
    sizes.push_back(static_cast<int>(v));
  }
  if (sizes.size() < 2) throw FormatError(path, std::string(kLayerSizesKey) + " = '" + sizes_text + "' needs >= 2 sizes");

  std::vector<Activation> activations;
  const std::string& activations_text = metadata_value(path, file, kActivationsKey);
  try {
    for (const auto& part : split_commas(activations_text)) activations.push_back(parse_activation(part, kActivationsKey));
  } catch (const ParameterError& e) {
    throw FormatError(path, e.what());
  }
  if (activations.size() != sizes.size() - 1) {
    throw FormatError(path, std::string(kActivationsKey) + " lists " + std::to_string(activations.size()) +
                                " activations, " + kLayerSizesKey + " needs " + std::to_string(sizes.size() - 1));
  }

  LoadedMlp out{Mlp(sizes, activations), {}};
  for (int l = 0; l < out.mlp.layer_count(); ++l) {
    auto& layer = out.mlp.layer(l);
    const std::string prefix = "layers." + std::to_string(l);
    const std::int64_t rows = sizes[static_cast<std::size_t>(l) + 1];
    const std::int64_t cols = sizes[static_cast<std::size_t>(l)];
    const Tensor& weight = tensor_with_shape(path, file, prefix + ".weight", {rows, cols});
    const Tensor& bias = tensor_with_shape(path, file, prefix + ".bias", {rows});
    layer.weight = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        weight.values.data(), rows, cols);
    layer.bias = Eigen::Map<const Mlp::Vector>(bias.values.data(), rows);
  }
  const std::size_t expected_tensors = 2 * static_cast<std::size_t>(out.mlp.layer_count());
  if (file.tensors.size() != expected_tensors) {
    throw FormatError(path, "holds " + std::to_string(file.tensors.size()) + " tensors, " + kLayerSizesKey +
                                " describes " + std::to_string(expected_tensors));
  }
  // read_safetensors already refuses NaN/Inf; this guards the conversion from F64.
  if (!out.mlp.all_finite()) throw FormatError(path, "non-finite weights");
  out.metadata = std::move(file.metadata);
  return out;
}

Mlp load_mlp(const std::string& path) { return load_mlp_with_metadata(path).mlp; }

}  // namespace fhdrl
