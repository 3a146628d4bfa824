#include <fhdrl/core/error.hpp>
#include <fhdrl/mapping/octomap_mapper.hpp>

#include "mapping/beam_model.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <fstream>

namespace fhdrl {

using mapping_detail::logit;

struct OctoMapMapper::Impl {
  Impl(const GridGeometry& g, const MapperConfig& config)
      : geometry(g), tree(g.resolution), grid(g, OccupancyGrid::kUnknown), threshold(logit(config.occupancy_threshold)),
        miss(logit(config.prob_miss)), hit_extension(config.hit_extension), hit_offset(mapping_detail::hit_offset(config)) {
    tree.setProbHit(config.prob_hit);
    tree.setProbMiss(config.prob_miss);
    tree.setClampingThresMin(config.clamp_min);
    tree.setClampingThresMax(config.clamp_max);
    tree.setOccupancyThres(config.occupancy_threshold);
    tree.enableChangeDetection(true);
    key_offset = tree.coordToKey(0.0);
    forgotten.assign(g.size(), 0);
    plane_key = tree.coordToKey(plane_z());
  }

  double plane_z() const { return 0.5 * geometry.resolution; }
  octomap::point3d to_tree(const Vec2& p) const {
    return {static_cast<float>(p.x() - geometry.origin.x()), static_cast<float>(p.y() - geometry.origin.y()),
            static_cast<float>(plane_z())};
  }
  Cell cell_of(const octomap::OcTreeKey& k) const {
    return {static_cast<int>(k[0]) - static_cast<int>(key_offset), static_cast<int>(k[1]) - static_cast<int>(key_offset)};
  }
  octomap::OcTreeKey key_of(Cell c) const {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(c.x + key_offset),
                              static_cast<octomap::key_type>(c.y + key_offset), plane_key);
  }
  bool on_grid(const octomap::OcTreeKey& k) const { return k[2] == plane_key && geometry.contains(cell_of(k)); }
  // Our occupancy rule (p > threshold), not OctoMap's (>=), so both backends classify alike.
  std::int8_t value_of(const octomap::OcTreeNode* node) const {
    if (node == nullptr) return OccupancyGrid::kUnknown;
    return node->getLogOdds() > threshold ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
  }

  void integrate(const LaserScan& scan, const Pose2& pose) {
    changed = {};
    const Vec2 origin = pose.position();
    if (!origin.allFinite() || !std::isfinite(pose.yaw)) return;
    const octomap::point3d sensor = to_tree(origin);
    // OctoMap's computeUpdate, written out because its maxrange test would turn a hit at exactly
    // range_max into a no-hit after float rounding: free keys per ray, endpoint keys occupied,
    // then occupied beats free so every voxel is updated once per scan.
    free_keys.clear();
    occupied_keys.clear();
    mapping_detail::for_each_beam(scan, pose, hit_extension, hit_offset,
                                  [&](const Vec2& hit_end, const Vec2& free_end, bool hit, std::size_t) {
      if (tree.computeRayKeys(sensor, to_tree(free_end), ray)) {
        for (const octomap::OcTreeKey& k : ray)
          if (on_grid(k)) free_keys.insert(k);
      }
      octomap::OcTreeKey k;
      if (hit && tree.coordToKeyChecked(to_tree(hit_end), k) && on_grid(k)) occupied_keys.insert(k);
    });
    for (const octomap::OcTreeKey& k : occupied_keys) free_keys.erase(k);
    // Cells reset_cells() set back to unknown hold log-odds 0, as a new node starts: they take
    // this update as a first observation, and their grid value is recomputed below.
    revived.clear();
    if (forgotten_count > 0) {
      for (const octomap::KeySet* keys : {&free_keys, &occupied_keys})
        for (const octomap::OcTreeKey& k : *keys) {
          const std::size_t i = geometry.index(cell_of(k));
          if (!forgotten[i]) continue;
          forgotten[i] = 0;
          --forgotten_count;
          revived.push_back(k);
        }
    }
    for (const octomap::OcTreeKey& k : free_keys) tree.updateNode(k, false);
    for (const octomap::OcTreeKey& k : occupied_keys) tree.updateNode(k, true);
    for (const octomap::OcTreeKey& k : revived) {
      const Cell c = cell_of(k);
      grid.at(c) = value_of(tree.search(k));
      changed = changed.united({c.x, c.y, c.x + 1, c.y + 1});
    }

    for (auto it = tree.changedKeysBegin(); it != tree.changedKeysEnd(); ++it) {
      const octomap::OcTreeKey& k = it->first;
      if (!on_grid(k)) continue;
      const Cell c = cell_of(k);
      if (forgotten[geometry.index(c)]) continue;
      const std::int8_t v = value_of(tree.search(k));
      std::int8_t& cell_value = grid.at(c);
      if (cell_value == v) continue;
      cell_value = v;
      changed = changed.united({c.x, c.y, c.x + 1, c.y + 1});
    }
    tree.resetChangeDetection();
  }

  GridGeometry geometry;
  octomap::OcTree tree;
  OccupancyGrid grid;
  CellRect changed;
  float threshold;
  float miss;  // log-odds of one miss from unknown
  double hit_extension;
  double hit_offset;
  octomap::key_type key_offset = 0;
  octomap::key_type plane_key = 0;
  octomap::KeyRay ray;
  octomap::KeySet free_keys, occupied_keys;
  // Per cell: set back to unknown by reset_cells() and not observed since. OctoMap cannot delete
  // one leaf safely (OcTreeBaseImpl::deleteNodeChild leaves an emptied parent's child array behind),
  // so such a node stays in the tree at log-odds 0 and the grid calls it unknown.
  std::vector<std::uint8_t> forgotten;
  std::size_t forgotten_count = 0;
  std::vector<octomap::OcTreeKey> revived;
};

OctoMapMapper::OctoMapMapper(const GridGeometry& geometry, const MapperConfig& config) {
  mapping_detail::validate_geometry(geometry);
  config.validate();
  impl_ = std::make_unique<Impl>(geometry, config);
}

OctoMapMapper::~OctoMapMapper() = default;
OctoMapMapper::OctoMapMapper(OctoMapMapper&&) noexcept = default;
OctoMapMapper& OctoMapMapper::operator=(OctoMapMapper&&) noexcept = default;

void OctoMapMapper::integrate(const LaserScan& scan, const Pose2& sensor_pose) { impl_->integrate(scan, sensor_pose); }
const OccupancyGrid& OctoMapMapper::grid() const { return impl_->grid; }
CellRect OctoMapMapper::last_changed() const { return impl_->changed; }

bool OctoMapMapper::saturated_free(std::size_t index) const {
  const Impl& m = *impl_;
  if (index >= m.grid.data.size() || m.grid.data[index] != OccupancyGrid::kFree) return false;
  const octomap::OcTreeNode* node = m.tree.search(m.key_of(m.geometry.cell(index)));
  return node != nullptr && node->getLogOdds() <= m.tree.getClampingThresMinLog();
}

CellRect OctoMapMapper::reset_cells(const std::vector<std::pair<Cell, CellState>>& cells) {
  Impl& m = *impl_;
  CellRect changed;
  for (const auto& [c, state] : cells) {
    if (state == CellState::Occupied)
      throw ParameterError("reset_cells.state", "must be Unknown or Free, got Occupied");
    if (!m.geometry.contains(c)) continue;
    const octomap::OcTreeKey key = m.key_of(c);
    const std::size_t i = m.geometry.index(c);
    const bool unknown = state == CellState::Unknown;
    if (m.tree.search(key) != nullptr || !unknown) m.tree.setNodeValue(key, unknown ? 0.0f : m.miss);
    if (unknown && !m.forgotten[i] && m.tree.search(key) != nullptr) {
      m.forgotten[i] = 1;
      ++m.forgotten_count;
    } else if (!unknown && m.forgotten[i]) {
      m.forgotten[i] = 0;
      --m.forgotten_count;
    }
    const std::int8_t v = m.forgotten[i] ? OccupancyGrid::kUnknown : m.value_of(m.tree.search(key));
    std::int8_t& cell_value = m.grid.at(c);
    if (cell_value == v) continue;
    cell_value = v;
    changed = changed.united({c.x, c.y, c.x + 1, c.y + 1});
  }
  m.tree.resetChangeDetection();
  return changed;
}
std::size_t OctoMapMapper::leaf_count() const { return impl_->tree.getNumLeafNodes(); }

std::optional<float> OctoMapMapper::log_odds(Cell c) const {
  if (!impl_->geometry.contains(c)) return std::nullopt;
  const octomap::OcTreeNode* node = impl_->tree.search(impl_->key_of(c));
  if (node == nullptr || impl_->forgotten[impl_->geometry.index(c)]) return std::nullopt;
  return node->getLogOdds();
}

void OctoMapMapper::write_bt(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw FileError(path, "cannot open for writing an OctoMap .bt file");
  if (!impl_->tree.writeBinaryConst(out) || !out.flush()) throw FileError(path, "failed writing the OctoMap .bt file");
}

OccupancyGrid read_bt(const std::string& path, const GridGeometry& geometry) {
  mapping_detail::validate_geometry(geometry);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open the OctoMap .bt file");
  octomap::OcTree tree(geometry.resolution);
  if (!tree.readBinary(in)) throw FormatError(path, "not a readable OctoMap binary (.bt) file");
  if (std::abs(tree.getResolution() - geometry.resolution) > 1e-9 * geometry.resolution)
    throw FormatError(path, "resolution " + std::to_string(tree.getResolution()) + " differs from the grid's " +
                                std::to_string(geometry.resolution));
  OccupancyGrid grid(geometry, OccupancyGrid::kUnknown);
  const double res = geometry.resolution;
  const double plane = 0.5 * res;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    // A pruned leaf covers a block of cells; cover them all.
    const double half = 0.5 * it.getSize();
    const octomap::point3d centre = it.getCoordinate();
    if (plane < centre.z() - half || plane >= centre.z() + half) continue;
    const int n = static_cast<int>(std::lround(it.getSize() / res));
    const int x0 = static_cast<int>(std::lround((centre.x() - half) / res));
    const int y0 = static_cast<int>(std::lround((centre.y() - half) / res));
    const std::int8_t v = tree.isNodeOccupied(*it) ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
    for (int y = std::max(y0, 0); y < std::min(y0 + n, geometry.height); ++y)
      for (int x = std::max(x0, 0); x < std::min(x0 + n, geometry.width); ++x) grid.at({x, y}) = v;
  }
  return grid;
}

}  // namespace fhdrl
