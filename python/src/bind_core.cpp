// Value types, grids as numpy views, map files, costmap inflation.
#include "bindings.hpp"

#include <fhdrl/core/costmap.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/laser_scan.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/io/map_io.hpp>
#include <fhdrl/planning/inflation.hpp>

#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <cstring>

namespace fhdrl::python {

namespace {

template <typename T>
using GridArray = nb::ndarray<nb::numpy, T, nb::ndim<2>, nb::c_contig>;

// A (height, width) view of a row-major grid buffer: row 0 is the grid's bottom row (the map's
// origin side), so arr[y, x] is cell (x, y) — flip it vertically to show it like the map image.
template <typename T>
GridArray<T> grid_view(std::vector<T>& data, const GridGeometry& g) {
  return GridArray<T>(data.data(), {static_cast<std::size_t>(g.height), static_cast<std::size_t>(g.width)}, nb::handle());
}

GridGeometry geometry_of(std::size_t height, std::size_t width, double resolution, std::tuple<double, double> origin) {
  GridGeometry g;
  g.width = static_cast<int>(width);
  g.height = static_cast<int>(height);
  g.resolution = resolution;
  g.origin = Vec2(std::get<0>(origin), std::get<1>(origin));
  require(resolution > 0.0 && std::isfinite(resolution), "resolution", "a positive number of metres per cell", resolution);
  return g;
}

std::tuple<double, double> tuple_of(const Vec2& v) { return {v.x(), v.y()}; }

void bind_values(nb::module_& m) {
  nb::class_<Pose2>(m, "Pose2", "A planar pose, map frame (REP-103): x, y in metres, yaw in radians CCW from +x.")
      .def(nb::init<>())
      .def("__init__", [](Pose2* p, double x, double y, double yaw) { new (p) Pose2{x, y, yaw}; },
           nb::arg("x"), nb::arg("y"), nb::arg("yaw") = 0.0)
      .def("__init__", [](Pose2* p, const std::tuple<double, double, double>& t) {
        new (p) Pose2{std::get<0>(t), std::get<1>(t), std::get<2>(t)};
      }, nb::arg("xyyaw"), "From (x, y, yaw): every argument taking a Pose2 takes such a tuple too.")
      .def_rw("x", &Pose2::x)
      .def_rw("y", &Pose2::y)
      .def_rw("yaw", &Pose2::yaw)
      .def("__iter__", [](const Pose2& p) { return nb::iter(nb::make_tuple(p.x, p.y, p.yaw)); })
      .def("__eq__", [](const Pose2& a, const Pose2& b) { return a.x == b.x && a.y == b.y && a.yaw == b.yaw; })
      .def("__repr__", [](const Pose2& p) {
        return "Pose2(x=" + std::to_string(p.x) + ", y=" + std::to_string(p.y) + ", yaw=" + std::to_string(p.yaw) + ")";
      });
  nb::implicitly_convertible<std::tuple<double, double, double>, Pose2>();
  nb::class_<Twist>(m, "Twist", "A velocity command, robot frame: v in m/s forward, omega in rad/s CCW.")
      .def("__init__", [](Twist* t, double v, double omega) { new (t) Twist{v, omega}; }, nb::arg("v") = 0.0,
           nb::arg("omega") = 0.0)
      .def_rw("v", &Twist::v)
      .def_rw("omega", &Twist::omega);
  nb::class_<GridGeometry>(m, "GridGeometry",
                           "Grid size in cells, resolution in metres per cell, origin = map-frame corner of cell (0, 0).")
      .def_ro("width", &GridGeometry::width)
      .def_ro("height", &GridGeometry::height)
      .def_ro("resolution", &GridGeometry::resolution)
      .def_prop_ro("origin", [](const GridGeometry& g) { return tuple_of(g.origin); })
      .def("cell_of", [](const GridGeometry& g, double x, double y) {
        const Cell c = g.cell_of(Vec2(x, y));
        return std::make_tuple(c.x, c.y);
      }, "The (x, y) cell holding a map-frame point (may lie off the grid).")
      .def("center", [](const GridGeometry& g, int x, int y) { return tuple_of(g.center({x, y})); },
           "Map-frame centre of cell (x, y), metres.");
}

void bind_grids(nb::module_& m) {
  nb::class_<OccupancyGrid>(m, "OccupancyGrid",
                            "ROS nav_msgs/OccupancyGrid values: -1 unknown, 0 free .. 100 occupied (int8).")
      .def("__init__",
           [](OccupancyGrid* grid, GridArray<const std::int8_t> data, double resolution, std::tuple<double, double> origin) {
             new (grid) OccupancyGrid(geometry_of(data.shape(0), data.shape(1), resolution, origin));
             std::memcpy(grid->data.data(), data.data(), grid->data.size());
           },
           nb::arg("data"), nb::arg("resolution"), nb::arg("origin") = std::make_tuple(0.0, 0.0),
           "A grid from a (height, width) int8 array (copied; row 0 = the bottom row at the origin).")
      .def_prop_ro("geometry", [](const OccupancyGrid& g) { return g.geometry; })
      .def_prop_ro("width", &OccupancyGrid::width)
      .def_prop_ro("height", &OccupancyGrid::height)
      .def_prop_ro("resolution", [](const OccupancyGrid& g) { return g.geometry.resolution; })
      .def_prop_ro("origin", [](const OccupancyGrid& g) { return tuple_of(g.geometry.origin); })
      .def_prop_ro("data", [](OccupancyGrid& g) { return grid_view(g.data, g.geometry); }, nb::rv_policy::reference_internal,
                   "(height, width) int8 view without a copy; arr[y, x] is cell (x, y), row 0 at the origin (bottom).")
      .def("counts", [](const OccupancyGrid& g) {
        const CellCounts c = count_cells(g);
        return std::make_tuple(c.free, c.occupied, c.unknown);
      }, "(free, occupied, unknown) cell counts.");
  nb::class_<Costmap>(m, "Costmap", "Nav2 costmap_2d values (uint8): 0 free, 1..252 inflated, 253 inscribed, 254 lethal, 255 unknown.")
      .def_prop_ro("geometry", [](const Costmap& c) { return c.geometry; })
      .def_prop_ro("width", [](const Costmap& c) { return c.geometry.width; })
      .def_prop_ro("height", [](const Costmap& c) { return c.geometry.height; })
      .def_prop_ro("data", [](Costmap& c) { return grid_view(c.data, c.geometry); }, nb::rv_policy::reference_internal,
                   "(height, width) uint8 view without a copy; arr[y, x] is cell (x, y), row 0 at the origin (bottom).");
  nb::class_<LaserScan>(m, "LaserScan", "sensor_msgs/LaserScan semantics (REP-117): no return = +inf, no reading (a dropout) = NaN.")
      .def_ro("angle_min", &LaserScan::angle_min)
      .def_ro("angle_increment", &LaserScan::angle_increment)
      .def_ro("range_min", &LaserScan::range_min)
      .def_ro("range_max", &LaserScan::range_max)
      .def_prop_ro("ranges", [](const LaserScan& s) {
        return owned_array<float, nb::ndim<1>>(s.ranges, {s.ranges.size()});
      }, nb::rv_policy::move, "Ranges in metres as a float32 array (a copy: the simulator reuses its buffer).");
}

void bind_map_io(nb::module_& m) {
  nb::enum_<MapMode>(m, "MapMode").value("trinary", MapMode::Trinary).value("scale", MapMode::Scale).value("raw", MapMode::Raw);
  nb::class_<MapMetadata>(m, "MapMetadata", "The fields of a map_server YAML file.")
      .def_ro("image", &MapMetadata::image)
      .def_ro("resolution", &MapMetadata::resolution)
      .def_prop_ro("origin", [](const MapMetadata& md) { return std::make_tuple(md.origin.x(), md.origin.y(), md.origin_yaw); })
      .def_ro("negate", &MapMetadata::negate)
      .def_ro("occupied_thresh", &MapMetadata::occupied_thresh)
      .def_ro("free_thresh", &MapMetadata::free_thresh)
      .def_ro("mode", &MapMetadata::mode);
  nb::class_<LoadedMap>(m, "LoadedMap")
      .def_ro("grid", &LoadedMap::grid, nb::rv_policy::reference_internal)
      .def_ro("metadata", &LoadedMap::metadata)
      .def_ro("yaml_path", &LoadedMap::yaml_path)
      .def_ro("image_path", &LoadedMap::image_path);
  m.def("load_map", &load_map, nb::arg("yaml_path"),
        "Loads a ROS map_server YAML + image; FileError / FormatError name the file and field.");
  m.def("save_map",
        [](const OccupancyGrid& grid, const std::string& yaml_path, MapMode mode, double occupied_thresh, double free_thresh) {
          MapSaveOptions options;
          options.mode = mode;
          options.occupied_thresh = occupied_thresh;
          options.free_thresh = free_thresh;
          save_map(grid, yaml_path, options);
        },
        nb::arg("grid"), nb::arg("yaml_path"), nb::arg("mode") = MapMode::Trinary, nb::arg("occupied_thresh") = 0.65,
        nb::arg("free_thresh") = 0.196, "Writes NAME.yaml and NAME.pgm (or .png in scale mode) as map_saver does, atomically.");
}

void bind_inflation(nb::module_& m) {
  nb::class_<InflationConfig>(m, "InflationConfig", "Nav2 inflation layer parameters (metres, 1/metres).")
      .def(nb::init<>())
      .def_rw("inscribed_radius", &InflationConfig::inscribed_radius)
      .def_rw("inflation_radius", &InflationConfig::inflation_radius)
      .def_rw("cost_scaling_factor", &InflationConfig::cost_scaling_factor)
      .def_rw("inflate_unknown", &InflationConfig::inflate_unknown);
  m.def("inflate", [](const OccupancyGrid& grid, const InflationConfig& config) { return inflate(grid, config); },
        nb::arg("grid"), nb::arg("config") = InflationConfig{}, "The Nav2 costmap of a grid (same geometry).");
}

}  // namespace

void bind_core(nb::module_& m) {
  bind_values(m);
  bind_grids(m);
  bind_map_io(m);
  bind_inflation(m);
}

}  // namespace fhdrl::python
