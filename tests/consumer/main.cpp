// A user's program: loads nothing, just proves headers and libraries link from an installed tree.
#include <fhdrl/core/ascii_grid.hpp>
#include <fhdrl/core/rng.hpp>

#include <iostream>

int main() {
  const fhdrl::OccupancyGrid grid = fhdrl::grid_from_ascii("..#\n.?.\n");
  const fhdrl::CellCounts counts = fhdrl::count_cells(grid);
  fhdrl::Rng rng(7);
  std::cout << "free=" << counts.free << " occupied=" << counts.occupied << " unknown=" << counts.unknown
            << " draw=" << rng.uniform() << "\n";
  return counts.free == 4 && counts.occupied == 1 && counts.unknown == 1 ? 0 : 1;
}
