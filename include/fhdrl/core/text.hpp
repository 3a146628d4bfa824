#pragma once
/// Small text helpers every module shares: number formatting, joining and splitting lists.
#include <string>
#include <vector>

namespace fhdrl {

/// `value` with exactly `decimals` digits after the point ("%.*f"): 3.14159, 2 -> "3.14".
std::string format_fixed(double value, int decimals);

/// `value` with at most `significant` significant digits ("%.*g"): 0.5 -> "0.5", 1e-7 -> "1e-07".
std::string format_general(double value, int significant = 6);

/// The items joined with `separator` between them: {"a", "b"}, ", " -> "a, b"; {} -> "".
std::string join(const std::vector<std::string>& items, const std::string& separator);

/// The parts of `text` between `separator`s, empty parts dropped: "a,,b," -> {"a", "b"}.
std::vector<std::string> split_nonempty(const std::string& text, char separator);

/// The parts of `text` between `separator`s, empty parts kept: "a,,b" -> {"a", "", "b"}; "" -> {}.
std::vector<std::string> split(const std::string& text, char separator);

}  // namespace fhdrl
