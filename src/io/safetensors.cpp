#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/safetensors.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

namespace fhdrl {
namespace {

using json = nlohmann::json;

constexpr const char* kMetadataKey = "__metadata__";

enum class DType { F32, F64, F16, BF16 };

struct DTypeInfo {
  const char* name;
  DType type;
  std::size_t bytes;
};

constexpr DTypeInfo kDTypes[] = {
    {"F32", DType::F32, 4}, {"F64", DType::F64, 8}, {"F16", DType::F16, 2}, {"BF16", DType::BF16, 2}};

bool host_is_little_endian() {
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

std::string shape_string(const std::vector<std::int64_t>& shape) {
  std::ostringstream os;
  os << '[';
  for (std::size_t i = 0; i < shape.size(); ++i) os << (i ? "," : "") << shape[i];
  os << ']';
  return os.str();
}

float half_to_float(std::uint16_t h) {
  const std::uint32_t sign = (h >> 15) & 1u;
  const std::uint32_t exponent = (h >> 10) & 0x1Fu;
  const std::uint32_t mantissa = h & 0x3FFu;
  float magnitude;
  if (exponent == 0) {
    magnitude = std::ldexp(static_cast<float>(mantissa), -24);  // subnormal: m * 2^-14 / 2^10
  } else if (exponent == 31) {
    magnitude = mantissa ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
  } else {
    magnitude = std::ldexp(static_cast<float>(mantissa | 0x400u), static_cast<int>(exponent) - 25);
  }
  return sign ? -magnitude : magnitude;
}

float bfloat16_to_float(std::uint16_t b) {
  const std::uint32_t bits = static_cast<std::uint32_t>(b) << 16;
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

void decode_values(DType type, const unsigned char* bytes, std::size_t count, std::vector<float>& out) {
  out.resize(count);
  switch (type) {
    case DType::F32:
      if (count) std::memcpy(out.data(), bytes, count * sizeof(float));
      break;
    case DType::F64:
      for (std::size_t i = 0; i < count; ++i) {
        double d;
        std::memcpy(&d, bytes + 8 * i, 8);
        out[i] = static_cast<float>(d);
      }
      break;
    case DType::F16:
    case DType::BF16:
      for (std::size_t i = 0; i < count; ++i) {
        std::uint16_t h;
        std::memcpy(&h, bytes + 2 * i, 2);
        out[i] = type == DType::F16 ? half_to_float(h) : bfloat16_to_float(h);
      }
      break;
  }
}

std::uint64_t read_u64_le(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// A tensor whose header entry has been validated but whose bytes are not decoded yet.
struct TensorEntry {
  std::string name;
  const DTypeInfo* dtype;
  std::vector<std::int64_t> shape;
  std::uint64_t begin;
  std::uint64_t end;
};

TensorEntry parse_entry(const std::string& path, const std::string& name, const json& entry,
                        std::uint64_t buffer_size) {
  const std::string where = "tensor '" + name + "': ";
  if (!entry.is_object()) throw FormatError(path, where + "header entry is not a JSON object");
  const auto dtype_it = entry.find("dtype");
  const auto shape_it = entry.find("shape");
  const auto offsets_it = entry.find("data_offsets");
  if (dtype_it == entry.end() || !dtype_it->is_string())
    throw FormatError(path, where + "missing string field 'dtype'");
  if (shape_it == entry.end() || !shape_it->is_array())
    throw FormatError(path, where + "missing array field 'shape'");
  if (offsets_it == entry.end() || !offsets_it->is_array() || offsets_it->size() != 2)
    throw FormatError(path, where + "'data_offsets' must be an array [begin, end]");

  TensorEntry out{name, nullptr, {}, 0, 0};
  const std::string dtype = dtype_it->get<std::string>();
  for (const auto& info : kDTypes)
    if (dtype == info.name) out.dtype = &info;
  if (!out.dtype) throw FormatError(path, where + "unknown or unsupported dtype '" + dtype + "' (expected F32, F64, F16 or BF16)");

  // Dimensions are bounded by the buffer size before multiplying, so the product cannot overflow
  // unless it is already far larger than the file.
  std::uint64_t count = 1;
  for (const auto& dim : *shape_it) {
    if (!dim.is_number_integer() || dim.get<std::int64_t>() < 0)
      throw FormatError(path, where + "shape entries must be non-negative integers");
    const auto d = static_cast<std::uint64_t>(dim.get<std::int64_t>());
    out.shape.push_back(static_cast<std::int64_t>(d));
    if (d != 0 && count > (buffer_size + 1) / d + 1)
      throw FormatError(path, where + "shape " + shape_string(out.shape) + " is larger than the file");
    count *= d;
  }
  for (const auto& off : *offsets_it)
    if (!off.is_number_unsigned() && !(off.is_number_integer() && off.get<std::int64_t>() >= 0))
      throw FormatError(path, where + "data_offsets must be non-negative integers");
  out.begin = (*offsets_it)[0].get<std::uint64_t>();
  out.end = (*offsets_it)[1].get<std::uint64_t>();
  if (out.begin > out.end || out.end > buffer_size) {
    std::ostringstream os;
    os << where << "data_offsets [" << out.begin << ", " << out.end << "] out of range of the " << buffer_size
       << "-byte data buffer";
    throw FormatError(path, os.str());
  }
  if (out.end - out.begin != count * out.dtype->bytes) {
    std::ostringstream os;
    os << where << "data_offsets span " << (out.end - out.begin) << " bytes but shape " << shape_string(out.shape)
       << " of " << dtype << " needs " << count * out.dtype->bytes;
    throw FormatError(path, os.str());
  }
  return out;
}

std::map<std::string, std::string> parse_metadata(const std::string& path, const json& meta) {
  if (!meta.is_object()) throw FormatError(path, std::string(kMetadataKey) + " must be a JSON object");
  std::map<std::string, std::string> out;
  for (auto it = meta.begin(); it != meta.end(); ++it) {
    if (!it->is_string())
      throw FormatError(path, std::string(kMetadataKey) + " value of '" + it.key() + "' must be a string");
    out.emplace(it.key(), it->get<std::string>());
  }
  return out;
}

}  // namespace

std::int64_t Tensor::element_count() const {
  std::int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

SafeTensors read_safetensors(const std::string& path) {
  if (!host_is_little_endian()) throw FileError(path, "safetensors reading needs a little-endian host");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open for reading");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FileError(path, "read error");

  if (bytes.size() < 8) {
    throw FormatError(path, "file too short (" + std::to_string(bytes.size()) +
                                " bytes) to hold the 8-byte safetensors header length");
  }
  const std::uint64_t header_size = read_u64_le(bytes.data());
  if (header_size > bytes.size() - 8) {
    throw FormatError(path, "header length " + std::to_string(header_size) + " runs beyond the file (" +
                                std::to_string(bytes.size()) + " bytes): truncated or not a safetensors file");
  }
  json header;
  try {
    header = json::parse(bytes.begin() + 8, bytes.begin() + 8 + static_cast<std::ptrdiff_t>(header_size));
  } catch (const json::exception& e) {
    throw FormatError(path, std::string("bad JSON header: ") + e.what());
  }
  if (!header.is_object()) throw FormatError(path, "JSON header is not an object");

  const std::uint64_t data_start = 8 + header_size;
  const std::uint64_t buffer_size = bytes.size() - data_start;
  SafeTensors out;
  std::vector<TensorEntry> entries;
  for (auto it = header.begin(); it != header.end(); ++it) {
    if (it.key() == kMetadataKey) {
      out.metadata = parse_metadata(path, *it);
    } else {
      entries.push_back(parse_entry(path, it.key(), *it, buffer_size));
    }
  }

  std::sort(entries.begin(), entries.end(), [](const TensorEntry& a, const TensorEntry& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
  });
  for (std::size_t i = 1; i < entries.size(); ++i) {
    if (entries[i].begin < entries[i - 1].end)
      throw FormatError(path, "tensor '" + entries[i].name + "': data overlaps tensor '" + entries[i - 1].name + "'");
  }

  for (const auto& e : entries) {
    Tensor t;
    t.shape = e.shape;
    const std::size_t count = static_cast<std::size_t>((e.end - e.begin) / e.dtype->bytes);
    decode_values(e.dtype->type, bytes.data() + data_start + e.begin, count, t.values);
    for (std::size_t i = 0; i < count; ++i) {
      if (!std::isfinite(t.values[i])) {
        throw FormatError(path, "tensor '" + e.name + "': non-finite value (NaN/Inf or beyond float range) at index " +
                                    std::to_string(i));
      }
    }
    out.tensors.emplace(e.name, std::move(t));
  }
  return out;
}

void write_safetensors(const std::string& path, const SafeTensors& content) {
  if (!host_is_little_endian()) throw FileError(path, "safetensors writing needs a little-endian host");
  json header = json::object();
  std::uint64_t offset = 0;
  for (const auto& [name, tensor] : content.tensors) {
    const std::string field = "tensor '" + name + "'";
    if (name == kMetadataKey) throw ParameterError(field, "name is reserved for metadata");
    for (auto d : tensor.shape)
      if (d < 0) throw ParameterError(field, "shape " + shape_string(tensor.shape) + " has a negative dimension");
    if (static_cast<std::uint64_t>(tensor.element_count()) != tensor.values.size()) {
      throw ParameterError(field, "shape " + shape_string(tensor.shape) + " needs " +
                                      std::to_string(tensor.element_count()) + " values, got " +
                                      std::to_string(tensor.values.size()));
    }
    for (std::size_t i = 0; i < tensor.values.size(); ++i)
      if (!std::isfinite(tensor.values[i]))
        throw ParameterError(field, "non-finite value at index " + std::to_string(i));
    const std::uint64_t bytes = tensor.values.size() * sizeof(float);
    header[name] = {{"dtype", "F32"}, {"shape", tensor.shape}, {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
  }
  if (!content.metadata.empty()) header[kMetadataKey] = content.metadata;

  std::string header_text = header.dump();
  // Readers that map the file expect the data buffer 8-byte aligned; the format pads with spaces.
  header_text.append((8 - header_text.size() % 8) % 8, ' ');

  std::string bytes;
  bytes.reserve(8 + header_text.size() + offset);
  std::uint64_t n = header_text.size();
  for (int i = 0; i < 8; ++i, n >>= 8) bytes.push_back(static_cast<char>(n & 0xFFu));
  bytes += header_text;
  for (const auto& entry : content.tensors) {
    const auto& values = entry.second.values;
    bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  }
  write_file_atomically(path, bytes);
}

}  // namespace fhdrl
