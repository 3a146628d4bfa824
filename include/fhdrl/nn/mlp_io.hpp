#pragma once
/// Mlp <-> safetensors. Tensor names follow a PyTorch state_dict of a module list called
/// "layers" holding only the Linear layers: "layers.<i>.weight" [out, in] (row-major) and
/// "layers.<i>.bias" [out], i = 0, 1, 2, ... counting Linear layers only. (An nn.Sequential that
/// interleaves activation modules numbers its Linear layers 0, 2, 4: rename keys before loading.)
/// "__metadata__" holds "fhdrl.layer_sizes" ("364,256,2") and "fhdrl.activations" ("relu,tanh").
#include <fhdrl/nn/mlp.hpp>

#include <map>
#include <string>

namespace fhdrl {

inline constexpr const char* kLayerSizesKey = "fhdrl.layer_sizes";
inline constexpr const char* kActivationsKey = "fhdrl.activations";

/// An Mlp with every metadata entry of its file (observation layout, scaling, training command...).
struct LoadedMlp {
  Mlp mlp;
  std::map<std::string, std::string> metadata;
};

/// Writes net to path (atomically). extra_metadata is stored beside the architecture keys;
/// it may not redefine them (ParameterError). Throws FileError on I/O failure.
void save_mlp(const Mlp& net, const std::string& path, std::map<std::string, std::string> extra_metadata = {});

/// Reads an Mlp written by save_mlp or by scripts/make_safetensors_fixture.py. Throws FormatError
/// naming the file for missing/bad architecture metadata, a missing tensor, a shape that does not
/// match the metadata, unexpected extra tensors, a truncated file or non-finite weights.
LoadedMlp load_mlp_with_metadata(const std::string& path);

/// load_mlp_with_metadata(path).mlp.
Mlp load_mlp(const std::string& path);

}  // namespace fhdrl
