"""The random numbers of the map generators (make_scenario_maps.py, make_clutter_map.py,
make_office_map.py): a 64-bit LCG with Knuth's MMIX constants, so the same seed gives the same map
bytes everywhere. Standard library only; imported from the generators' own folder."""


class Lcg:
    """64-bit LCG (Knuth's MMIX constants); deterministic everywhere."""

    def __init__(self, seed):
        self.state = (seed * 6364136223846793005 + 1442695040888963407) % (1 << 64)

    def _next(self):
        self.state = (self.state * 6364136223846793005 + 1442695040888963407) % (1 << 64)
        return self.state

    def uniform(self, lo, hi):
        """A float in [lo, hi), from the state's top 53 bits."""
        return lo + (hi - lo) * ((self._next() >> 11) / float(1 << 53))

    def below(self, n):
        """An integer in [0, n), from the state's top 31 bits."""
        return (self._next() >> 33) % n
