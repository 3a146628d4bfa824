#pragma once
// Hand-drawn maps the scoring suites share.
namespace fhdrl::test {

// 1 m cells. Robot at (4.5, 5.5). A (left, x = 1) is Euclidean-nearer but the wall at x = 3 forces
// a detour; B (top, x = 9..10) is farther as the crow flies and nearer by path.
inline constexpr const char* kDetourMap = R"(
    #########??####
    #?.#..........#
    #?.#..........#
    #..#..........#
    #..#..........#
    #..#..........#
    #.............#
    ###############
  )";

}  // namespace fhdrl::test
