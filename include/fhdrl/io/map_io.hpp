#pragma once
/// ROS map_server maps: a YAML metadata file plus an image (PGM P2/P5 8- or 16-bit, PNG, or any
/// other format OpenCV decodes), read and classified exactly as nav2_map_server's map_io does.
///
/// Pixel classification (per pixel, like map_server with GraphicsMagick):
///   shade = mean of the colour channels / maxval (grey images: the grey value / maxval);
///           in Trinary mode an alpha channel, when present, is averaged in as a fourth channel;
///   occ   = negate ? shade : 1 - shade;
///   Trinary: occ > occupied_thresh -> 100, occ < free_thresh -> 0, else -1;
///   Scale:   alpha not opaque -> -1, else as Trinary but in-between values become
///            rint(100 (occ - free) / (occupied - free));
///   Raw:     v = round(255 shade) (the 8-bit pixel value, negate ignored): 0..100 -> v, else -1
///            (so the 255 that map_saver writes for unknown reads back as -1).
/// Image row 0 is the top of the map; grid row 0 is the bottom (grid_geometry.hpp).
/// The YAML origin yaw is kept in MapMetadata::origin_yaw; GridGeometry has no rotation, so the
/// grid itself is axis-aligned (every map in use has yaw 0).
#include <fhdrl/core/occupancy_grid.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace fhdrl {

/// Physical bounds a loaded map must keep (a bad file is refused naming the field, not left to
/// overflow or exhaust memory): metres per pixel, origin coordinates, and cells (image pixels;
/// 10^8 is a 10 km square at 1 m or a 500 m square at 5 cm).
inline constexpr double kMinMapResolution = 1e-4;
inline constexpr double kMaxMapResolution = 10.0;
inline constexpr double kMaxMapOriginMetres = 1e6;
inline constexpr std::size_t kMaxMapCells = 100'000'000;

enum class MapMode { Trinary, Scale, Raw };

/// "trinary", "scale" or "raw" (map_server's spelling).
std::string to_string(MapMode mode);
/// The mode named by map_server's spelling, or nullopt for any other text.
std::optional<MapMode> map_mode_from_string(std::string_view text);

/// The fields of a map_server YAML file.
struct MapMetadata {
  std::string image;               ///< as written in the YAML: relative to the YAML's folder unless absolute
  double resolution = 0.05;        ///< metres per pixel
  Vec2 origin{0.0, 0.0};           ///< map-frame position of the lower-left pixel's outer corner, metres
  double origin_yaw = 0.0;         ///< radians (kept, not applied: see the file comment)
  bool negate = false;             ///< true: dark pixels are free
  double occupied_thresh = 0.65;   ///< occ above this is occupied, in [0, 1]
  double free_thresh = 0.196;      ///< occ below this is free, in [0, 1]
  MapMode mode = MapMode::Trinary; ///< absent in the YAML -> Trinary
};

struct LoadedMap {
  OccupancyGrid grid;
  MapMetadata metadata;
  std::string yaml_path;   ///< as given to load_map
  std::string image_path;  ///< the image actually read (metadata.image resolved against the YAML's folder)
};

/// Parses and checks a map_server YAML file. Throws FileError when it cannot be read, FormatError
/// naming the file and the field when a required field (image, resolution, origin, occupied_thresh,
/// free_thresh) is missing or malformed, resolution is not positive, a threshold lies outside
/// [0, 1] or free_thresh >= occupied_thresh. negate is optional (default 0), mode too (trinary).
MapMetadata load_map_metadata(const std::string& yaml_path);

/// The image path a YAML's `image` field names: absolute as is, else relative to the YAML's folder.
std::string map_image_path(const std::string& yaml_path, const std::string& image);

/// Loads a map_server YAML and its image into a grid (resolution metres/cell, origin map frame).
/// Errors as load_map_metadata; a missing image is a FileError and a corrupt or truncated one a
/// FormatError, both naming the image file.
LoadedMap load_map(const std::string& yaml_path);

/// How save_map writes a grid (map_saver's parameters).
struct MapSaveOptions {
  MapMode mode = MapMode::Trinary;
  /// Trinary: cells >= rint(100 occupied_thresh) are written black (0), written to the YAML as is.
  double occupied_thresh = 0.65;
  /// Trinary: cells <= rint(100 free_thresh) are written 254, the rest grey 205 (unknown).
  /// Default 0.196 (ROS 1 map_saver), not Nav2's 0.25: with 0.25 in the YAML the grey 205 reads
  /// back as free ((255 - 205) / 255 = 0.196 < 0.25), so unknown space would turn into free space.
  double free_thresh = 0.196;
  double origin_yaw = 0.0;  ///< radians, written as the third origin value
  /// Throws ParameterError naming the field unless 0 <= free_thresh < occupied_thresh <= 1.
  void validate() const;
};

/// Writes NAME.yaml and its image beside it: NAME.pgm (P5) in Trinary and Raw mode, NAME.png
/// (grey + alpha, as map_saver: Scale needs transparency) in Scale mode. NAME is yaml_path without
/// a ".yaml"/".yml" ending. Trinary pixels: free 254, occupied 0, unknown 205; Raw: value, unknown
/// 255; Scale: grey 255 (100 - v) / 100, unknown transparent. Both files are encoded before either
/// is touched and each is replaced atomically (temp file + rename), so a failure leaves no partial
/// file. Throws ParameterError for bad options or an empty grid, FileError when a file can't be written.
void save_map(const OccupancyGrid& grid, const std::string& yaml_path, const MapSaveOptions& options = {});

}  // namespace fhdrl
