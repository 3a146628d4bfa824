#pragma once
/// safetensors weights files (https://huggingface.co/docs/safetensors): an 8-byte little-endian
/// header length N, N bytes of JSON header, then the raw little-endian tensor bytes.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fhdrl {

/// One tensor, values in row-major (C) order as safetensors and PyTorch store them.
struct Tensor {
  std::vector<std::int64_t> shape;
  std::vector<float> values;

  /// Product of the shape (1 for a scalar with an empty shape).
  std::int64_t element_count() const;
};

/// A whole safetensors file: named tensors plus the string-to-string "__metadata__" table.
struct SafeTensors {
  std::map<std::string, Tensor> tensors;
  std::map<std::string, std::string> metadata;
};

/// Reads a safetensors file; F32, F64, F16 and BF16 tensors are converted to float.
/// Throws FileError if the file cannot be read and FormatError (naming the file and the tensor)
/// for a short file, a header length beyond the file, bad JSON, an unknown dtype, offsets out of
/// range, overlapping or not matching shape x dtype size, and NaN/Inf values.
SafeTensors read_safetensors(const std::string& path);

/// Writes every tensor as F32 with keys in sorted order; the file is written to a temporary
/// sibling and renamed, so a reader never sees a half-written file. Throws ParameterError for a
/// tensor whose shape does not match its value count or that holds NaN/Inf, FileError on I/O failure.
void write_safetensors(const std::string& path, const SafeTensors& content);

}  // namespace fhdrl
