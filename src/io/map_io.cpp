#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>
#include <fhdrl/io/map_io.hpp>

#include "io/yaml_sections.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <utility>
#include <optional>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <vector>

namespace fhdrl {
namespace {

// ---------------------------------------------------------------- YAML

std::string shortest(double v) {
  // The shortest decimal that parses back to the same double, so a saved map reloads bit-exactly.
  for (int precision = 1; precision <= 17; ++precision) {
    std::ostringstream os;
    os.imbue(std::locale::classic());
    os.precision(precision);
    os << v;
    if (std::stod(os.str()) == v) return os.str();
  }
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string node_text(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a map";
  return "nothing";
}

YAML::Node required_field(const YAML::Node& doc, const std::string& yaml_path, const std::string& key) {
  const YAML::Node node = doc[key];
  if (!node.IsDefined() || node.IsNull()) throw FormatError(yaml_path, "missing required field '" + key + "'");
  return node;
}

double number_field(const YAML::Node& node, const std::string& yaml_path, const std::string& key) {
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    throw FormatError(yaml_path, "field '" + key + "': expected a number, got " + node_text(node));
  }
}

[[noreturn]] void bad_value(const std::string& yaml_path, const std::string& key, const std::string& expected,
                            double value) {
  throw FormatError(yaml_path, "field '" + key + "': must be " + expected + ", got " + shortest(value));
}

// ---------------------------------------------------------------- images

// Decoded pixels, channel-interleaved; values in [0, maxval].
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;  // 1 grey, 2 grey+alpha, 3 colour, 4 colour+alpha
  int maxval = 255;
  std::vector<std::uint16_t> samples;
  bool has_alpha() const { return channels == 2 || channels == 4; }
};

// A hand-written PGM reader: map_saver and GIMP put '#' comments between header tokens,
// which not every decoder accepts, and 16-bit and ASCII (P2) files must read exactly.
class PgmReader {
 public:
  PgmReader(const std::string& bytes, const std::string& path) : b_(bytes), path_(path) {}

  Image read() {
    const bool ascii = b_[1] == '2';
    pos_ = 2;
    Image img;
    img.width = header_int("width");
    img.height = header_int("height");
    img.maxval = header_int("maxval");
    if (img.width <= 0 || img.height <= 0) fail("image size must be positive, got " + size_text(img));
    if (img.maxval < 1 || img.maxval > 65535) fail("maxval must be in 1..65535, got " + std::to_string(img.maxval));
    if (static_cast<double>(img.width) * img.height > static_cast<double>(kMaxMapCells))
      fail("image of " + size_text(img) + " pixels is larger than the " + std::to_string(kMaxMapCells) +
           " cells a map may have");
    const std::size_t count = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
    if (ascii) {
      // Every ASCII sample takes at least two bytes: refuse sizes the file cannot hold before allocating.
      if (count > b_.size())
          fail("truncated: " + size_text(img) + " pixels cannot fit in " + std::to_string(b_.size()) + " bytes");
      img.samples.resize(count);
      for (std::size_t i = 0; i < count; ++i) {
        const long v = next_int("pixel " + std::to_string(i));
        if (v > img.maxval)
            fail("pixel " + std::to_string(i) + " is " + std::to_string(v) + ", above maxval " +
                 std::to_string(img.maxval));
        img.samples[i] = static_cast<std::uint16_t>(v);
      }
      return img;
    }
    // Exactly one whitespace byte separates maxval from binary data (which may start with a
    // byte that looks like whitespace or '#').
    if (pos_ >= b_.size() || !std::isspace(static_cast<unsigned char>(b_[pos_])))
        fail("truncated: no pixel data after the header");
    ++pos_;
    const std::size_t bytes_per_sample = img.maxval > 255 ? 2 : 1;
    const std::size_t need = count * bytes_per_sample;
    const std::size_t have = b_.size() - pos_;
    if (have < need)
        fail("truncated: expected " + std::to_string(need) + " bytes of pixel data for " + size_text(img) +
             ", found " + std::to_string(have));
    img.samples.resize(count);
    const auto* p = reinterpret_cast<const unsigned char*>(b_.data() + pos_);
    for (std::size_t i = 0; i < count; ++i) {
      const unsigned v = bytes_per_sample == 2 ? (unsigned{p[2 * i]} << 8) | p[2 * i + 1] : unsigned{p[i]};
      if (v > static_cast<unsigned>(img.maxval))
          fail("pixel " + std::to_string(i) + " is " + std::to_string(v) + ", above maxval " +
               std::to_string(img.maxval));
      img.samples[i] = static_cast<std::uint16_t>(v);
    }
    return img;
  }

 private:
  static std::string size_text(const Image& img) {
    return std::to_string(img.width) + "x" + std::to_string(img.height);
  }
  [[noreturn]] void fail(const std::string& what) const { throw FormatError(path_, "PGM: " + what); }

  void skip_space_and_comments() {
    while (pos_ < b_.size()) {
      const char c = b_[pos_];
      if (c == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        return;
      }
    }
  }

  long next_int(const std::string& what) {
    skip_space_and_comments();
    if (pos_ >= b_.size()) fail("truncated: file ends before " + what);
    if (!std::isdigit(static_cast<unsigned char>(b_[pos_])))
        fail("expected a number for " + what + ", got '" + std::string(1, b_[pos_]) + "'");
    long v = 0;
    while (pos_ < b_.size() && std::isdigit(static_cast<unsigned char>(b_[pos_]))) {
      v = v * 10 + (b_[pos_] - '0');
      if (v > 1'000'000'000L) fail(what + " is too large");
      ++pos_;
    }
    return v;
  }

  int header_int(const std::string& what) {
    const long v = next_int(what);
    if (pos_ < b_.size() && !std::isspace(static_cast<unsigned char>(b_[pos_])) && b_[pos_] != '#')
      fail("expected whitespace after " + what);
    return static_cast<int>(v);
  }

  const std::string& b_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

Image decode_with_opencv(const std::string& bytes, const std::string& path) {
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  cv::Mat mat;
  try {
    mat = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw FormatError(path, std::string("cannot decode image: ") + e.what());
  }
  if (mat.empty())
      throw FormatError(path, "not a PGM (P2/P5) and not an image OpenCV can decode (bad magic or corrupt data)");
  Image img;
  img.width = mat.cols;
  img.height = mat.rows;
  img.channels = mat.channels();
  if (img.channels < 1 || img.channels > 4)
      throw FormatError(path, "unsupported channel count " + std::to_string(img.channels));
  if (mat.depth() == CV_8U) {
    img.maxval = 255;
  } else if (mat.depth() == CV_16U) {
    img.maxval = 65535;
  } else {
    throw FormatError(path, "unsupported pixel depth (only 8- and 16-bit images)");
  }
  img.samples.resize(static_cast<std::size_t>(img.width) * img.height * img.channels);
  std::size_t k = 0;
  for (int y = 0; y < mat.rows; ++y) {
    for (int x = 0; x < mat.cols * img.channels; ++x) {
      img.samples[k++] = mat.depth() == CV_8U ? mat.ptr<std::uint8_t>(y)[x] : mat.ptr<std::uint16_t>(y)[x];
    }
  }
  // OpenCV orders colour as BGR(A); classification only averages the colour channels, so the
  // order does not matter, and alpha stays last.
  return img;
}

// The size a PNG declares in its IHDR chunk (bytes 16..23, big-endian), read before decoding so
// that a small file claiming a huge image is refused without allocating it.
std::optional<std::pair<std::uint32_t, std::uint32_t>> png_size(const std::string& bytes) {
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 24 || bytes.compare(0, 8, kSignature, 8) != 0) return std::nullopt;
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  return std::make_pair(be32(16), be32(20));
}

void require_cell_count(std::uint64_t width, std::uint64_t height, const std::string& path) {
  if (width * height > kMaxMapCells)  // both below 2^32: the product cannot overflow
    throw FormatError(path, "image of " + std::to_string(width) + "x" + std::to_string(height) +
                                " pixels is larger than the " + std::to_string(kMaxMapCells) + " cells a map may have");
}

Image read_image(const std::string& path) {
  // /dev/zero, a FIFO or a directory would be read for ever or not at all.
  if (!std::filesystem::is_regular_file(path)) {
    if (std::filesystem::exists(path)) throw FileError(path, "the map image is not a regular file");
    throw FileError(path, "no such map image file");
  }
  const std::string bytes = read_file(path);
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '5')) {
    Image img = PgmReader(bytes, path).read();
    return img;
  }
  // Other netpbm kinds (P1/P4 bitmaps, P3/P6 colour) are not map images: a P4 header over P5 data
  // would decode as noise.
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7')
    throw FormatError(path, "netpbm format P" + std::string(1, bytes[1]) + " is not a map image (PGM P2 or P5 only)");
  if (bytes.empty()) throw FormatError(path, "empty image file");
  if (const auto size = png_size(bytes)) require_cell_count(size->first, size->second, path);
  Image img = decode_with_opencv(bytes, path);
  require_cell_count(static_cast<std::uint64_t>(img.width), static_cast<std::uint64_t>(img.height), path);
  return img;
}

std::int8_t classify_pixel(const Image& img, std::size_t pixel, const MapMetadata& m) {
  const std::uint16_t* s = img.samples.data() + pixel * static_cast<std::size_t>(img.channels);
  const double max = img.maxval;
  double sum = 0.0;
  int n = 0;
  if (img.channels <= 2) {
    sum = s[0];
    n = 1;
  } else {
    sum = static_cast<double>(s[0]) + s[1] + s[2];
    n = 3;
  }
  const double alpha = img.has_alpha() ? s[img.channels - 1] : max;
  if (m.mode == MapMode::Trinary && img.has_alpha()) {
    // map_server averages alpha in as a fourth channel in trinary mode (with grey counted as
    // three equal colour channels), so a transparent white pixel reads as mid-grey.
    if (n == 1) sum *= 3.0;
    sum += alpha;
    n = 4;
  }
  const double shade = sum / n / max;
  const double occ = m.negate ? shade : 1.0 - shade;
  switch (m.mode) {
    case MapMode::Trinary:
      if (m.occupied_thresh < occ) return OccupancyGrid::kOccupied;
      if (occ < m.free_thresh) return OccupancyGrid::kFree;
      return OccupancyGrid::kUnknown;
    case MapMode::Scale:
      if (alpha != max) return OccupancyGrid::kUnknown;
      if (m.occupied_thresh < occ) return OccupancyGrid::kOccupied;
      if (occ < m.free_thresh) return OccupancyGrid::kFree;
      return static_cast<std::int8_t>(std::rint((occ - m.free_thresh) / (m.occupied_thresh - m.free_thresh) * 100.0));
    case MapMode::Raw: {
      const double v = std::round(shade * 255.0);
      return (v >= 0.0 && v <= 100.0) ? static_cast<std::int8_t>(v) : OccupancyGrid::kUnknown;
    }
  }
  return OccupancyGrid::kUnknown;
}

std::string strip_yaml_extension(const std::string& path) {
  for (const char* ext : {".yaml", ".yml"}) {
    const std::string e(ext);
    if (path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0)
        return path.substr(0, path.size() - e.size());
  }
  return path;
}

// A file name as a YAML scalar: plain when safe, else double-quoted.
std::string yaml_scalar(const std::string& text) {
  bool plain = !text.empty();
  for (char c : text)
    plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' || c == '/');
  if (plain) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

std::string pgm_bytes(int width, int height, const std::vector<std::uint8_t>& pixels) {
  std::string out =
      "P5\n# CREATOR: fhdrl save_map\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  out.append(reinterpret_cast<const char*>(pixels.data()), pixels.size());
  return out;
}

}  // namespace

std::string to_string(MapMode mode) {
  switch (mode) {
    case MapMode::Trinary: return "trinary";
    case MapMode::Scale: return "scale";
    case MapMode::Raw: return "raw";
  }
  return "trinary";
}

std::optional<MapMode> map_mode_from_string(std::string_view text) {
  if (text == "trinary") return MapMode::Trinary;
  if (text == "scale") return MapMode::Scale;
  if (text == "raw") return MapMode::Raw;
  return std::nullopt;
}

std::string map_image_path(const std::string& yaml_path, const std::string& image) {
  const std::filesystem::path img(image);
  if (img.is_absolute()) return image;
  const std::filesystem::path dir = std::filesystem::path(yaml_path).parent_path();
  return dir.empty() ? image : (dir / img).string();
}

MapMetadata load_map_metadata(const std::string& yaml_path) {
  const std::string text = read_file(yaml_path);
  const YAML::Node doc = yaml_sections::load_text(text, yaml_path);
  if (!doc.IsMap()) throw FormatError(yaml_path, "expected a YAML map of map_server fields, got " + node_text(doc));

  MapMetadata m;
  const YAML::Node image = required_field(doc, yaml_path, "image");
  if (!image.IsScalar() || image.Scalar().empty())
      throw FormatError(yaml_path, "field 'image': expected a file name, got " + node_text(image));
  m.image = image.Scalar();

  m.resolution = number_field(required_field(doc, yaml_path, "resolution"), yaml_path, "resolution");
  if (!(m.resolution >= kMinMapResolution && m.resolution <= kMaxMapResolution))
      bad_value(yaml_path, "resolution",
                "metres per pixel in [" + shortest(kMinMapResolution) + ", " + shortest(kMaxMapResolution) + "]",
                m.resolution);

  const YAML::Node origin = required_field(doc, yaml_path, "origin");
  if (!origin.IsSequence() || origin.size() != 3)
    throw FormatError(yaml_path, "field 'origin': expected [x, y, yaw] (3 numbers), got " +
                                     (origin.IsSequence() ? std::to_string(origin.size()) + " elements"
                                                          : node_text(origin)));
  const double ox = number_field(origin[0], yaml_path, "origin[0]");
  const double oy = number_field(origin[1], yaml_path, "origin[1]");
  m.origin_yaw = number_field(origin[2], yaml_path, "origin[2]");
  const char* names[] = {"origin[0]", "origin[1]"};
  for (int k = 0; k < 2; ++k) {
    const double v = k == 0 ? ox : oy;
    if (!(std::abs(v) <= kMaxMapOriginMetres))
      bad_value(yaml_path, names[k], "finite metres within ±" + shortest(kMaxMapOriginMetres), v);
  }
  if (!std::isfinite(m.origin_yaw)) bad_value(yaml_path, "origin[2]", "a finite yaw in radians", m.origin_yaw);
  m.origin = Vec2(ox, oy);

  m.occupied_thresh = number_field(required_field(doc, yaml_path, "occupied_thresh"), yaml_path, "occupied_thresh");
  m.free_thresh = number_field(required_field(doc, yaml_path, "free_thresh"), yaml_path, "free_thresh");
  if (!(m.occupied_thresh >= 0.0 && m.occupied_thresh <= 1.0))
      bad_value(yaml_path, "occupied_thresh", "in [0, 1]", m.occupied_thresh);
  if (!(m.free_thresh >= 0.0 && m.free_thresh <= 1.0)) bad_value(yaml_path, "free_thresh", "in [0, 1]", m.free_thresh);
  if (!(m.free_thresh < m.occupied_thresh))
    bad_value(yaml_path, "free_thresh", "below occupied_thresh " + shortest(m.occupied_thresh), m.free_thresh);

  const YAML::Node negate = doc["negate"];
  if (negate.IsDefined() && !negate.IsNull()) {
    // map_server reads negate as an int first and falls back to a bool (0/1 and true/false both occur).
    try {
      m.negate = negate.as<int>() != 0;
    } catch (const YAML::Exception&) {
      try {
        m.negate = negate.as<bool>();
      } catch (const YAML::Exception&) {
        throw FormatError(yaml_path, "field 'negate': expected 0, 1, true or false, got " + node_text(negate));
      }
    }
  }

  const YAML::Node mode = doc["mode"];
  if (mode.IsDefined() && !mode.IsNull()) {
    const auto parsed = mode.IsScalar() ? map_mode_from_string(mode.Scalar()) : std::nullopt;
    if (!parsed) throw FormatError(yaml_path, "field 'mode': expected trinary, scale or raw, got " + node_text(mode));
    m.mode = *parsed;
  }
  return m;
}

LoadedMap load_map(const std::string& yaml_path) {
  LoadedMap out;
  out.yaml_path = yaml_path;
  out.metadata = load_map_metadata(yaml_path);
  out.image_path = map_image_path(yaml_path, out.metadata.image);
  const Image img = read_image(out.image_path);

  GridGeometry g;
  g.width = img.width;
  g.height = img.height;
  g.resolution = out.metadata.resolution;
  g.origin = out.metadata.origin;
  out.grid = OccupancyGrid(g, OccupancyGrid::kUnknown);
  for (int y = 0; y < img.height; ++y) {
    const int row = img.height - 1 - y;  // image row 0 is the top of the map
    for (int x = 0; x < img.width; ++x) {
      const std::size_t pixel = static_cast<std::size_t>(y) * img.width + x;
      out.grid.data[static_cast<std::size_t>(row) * img.width + x] = classify_pixel(img, pixel, out.metadata);
    }
  }
  return out;
}

void MapSaveOptions::validate() const {
  require(occupied_thresh >= 0.0 && occupied_thresh <= 1.0, "MapSaveOptions.occupied_thresh", "in [0, 1]",
          occupied_thresh);
  require(free_thresh >= 0.0 && free_thresh <= 1.0, "MapSaveOptions.free_thresh", "in [0, 1]", free_thresh);
  require(free_thresh < occupied_thresh, "MapSaveOptions.free_thresh", "below occupied_thresh", free_thresh);
  require(std::isfinite(origin_yaw), "MapSaveOptions.origin_yaw", "finite", origin_yaw);
}

void save_map(const OccupancyGrid& grid, const std::string& yaml_path, const MapSaveOptions& options) {
  options.validate();
  const GridGeometry& g = grid.geometry;
  require(g.width > 0 && g.height > 0, "grid.geometry", "a non-empty grid (width, height > 0), width", g.width);
  require(grid.data.size() == g.size(), "grid.data", "of size width*height, size",
          static_cast<double>(grid.data.size()));
  require(g.resolution > 0.0, "grid.geometry.resolution", "positive", g.resolution);

  const std::string base = strip_yaml_extension(yaml_path);
  const std::string image_path = base + (options.mode == MapMode::Scale ? ".png" : ".pgm");
  const std::string image_name = std::filesystem::path(image_path).filename().string();

  std::string image_bytes;
  const int free_max = static_cast<int>(std::rint(options.free_thresh * 100.0));
  const int occupied_min = static_cast<int>(std::rint(options.occupied_thresh * 100.0));
  if (options.mode == MapMode::Scale) {
    cv::Mat img(g.height, g.width, CV_8UC4);
    for (int y = 0; y < g.height; ++y) {
      auto* px = img.ptr<cv::Vec4b>(y);
      for (int x = 0; x < g.width; ++x) {
        const int v = grid.data[static_cast<std::size_t>(g.height - 1 - y) * g.width + x];
        if (v < 0 || v > 100) {
          px[x] = cv::Vec4b(128, 128, 128, 0);
        } else {
          const auto grey = static_cast<std::uint8_t>(std::lround((100.0 - v) / 100.0 * 255.0));
          px[x] = cv::Vec4b(grey, grey, grey, 255);
        }
      }
    }
    std::vector<std::uint8_t> encoded;
    if (!cv::imencode(".png", img, encoded)) throw FileError(image_path, "PNG encoding failed");
    image_bytes.assign(encoded.begin(), encoded.end());
  } else {
    std::vector<std::uint8_t> pixels(g.size());
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        const int v = grid.data[static_cast<std::size_t>(g.height - 1 - y) * g.width + x];
        std::uint8_t p = 205;
        if (options.mode == MapMode::Raw) {
          p = (v < 0 || v > 100) ? 255 : static_cast<std::uint8_t>(v);
        } else if (v < 0 || v > 100) {
          p = 205;
        } else if (v <= free_max) {
          p = 254;
        } else if (v >= occupied_min) {
          p = 0;
        }
        pixels[static_cast<std::size_t>(y) * g.width + x] = p;
      }
    }
    image_bytes = pgm_bytes(g.width, g.height, pixels);
  }

  std::ostringstream yaml;
  yaml << "image: " << yaml_scalar(image_name) << "\n"
       << "mode: " << to_string(options.mode) << "\n"
       << "resolution: " << shortest(g.resolution) << "\n"
       << "origin: [" << shortest(g.origin.x()) << ", " << shortest(g.origin.y()) << ", "
       << shortest(options.origin_yaw) << "]\n"
       << "negate: 0\n"
       << "occupied_thresh: " << shortest(options.occupied_thresh) << "\n"
       << "free_thresh: " << shortest(options.free_thresh) << "\n";

  // Image first: a YAML that exists always names a complete image.
  write_file_atomically(image_path, image_bytes);
  write_file_atomically(yaml_path, yaml.str());
}

}  // namespace fhdrl
