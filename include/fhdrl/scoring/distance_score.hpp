#pragma once
/// The paper's exponential-hyperbolic distance score D.
namespace fhdrl {

/// D(d) = tanh( e^(d/β) · σ( e^(d/β) · (1 − csch(d/α)) ) ) for a distance d >= 0 in metres, α, β > 0
/// in metres; σ is the logistic function. D -> 0 as d -> 0 (csch -> ∞ drives σ to 0; d = 0 returns
/// that limit, 0, exactly) and D -> 1 far away. Increasing in d whenever α < β.
double distance_score(double d, double alpha, double beta);

/// The logistic function 1 / (1 + e^(−x)), evaluated without overflow for any x (dimensionless).
double logistic(double x);

}  // namespace fhdrl
