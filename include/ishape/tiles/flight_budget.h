// include/ishape/tiles/flight_budget.h
#pragma once
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace ishape {

// The bytes the tiles in flight may take together, claimed as they grow: a tile's halo may take
// in many times its owned points (a tile of 1 751 owned points held 170 604 at 2·10^7), so a
// bound on the tiles in flight from their owned points alone was passed when two large tiles
// ran together. A tile claims, before each halo round, what its held points will take; it waits
// while the claims would pass the budget, unless every other tile in flight waits too: then it
// goes on, so the tiles never all wait and a tile larger than the budget still runs (alone,
// while the others wait). Waiting changes when a tile is computed, never what.
class FlightBudget {
 public:
  explicit FlightBudget(std::uint64_t bytes) : bytes_(bytes) {}

  // One tile's claim, from its start to its end (returned when destroyed).
  class Claim {
   public:
    // Claims `bytes` at once (as grow_to).
    explicit Claim(FlightBudget& budget, std::uint64_t bytes = 0);
    ~Claim();
    Claim(const Claim&) = delete;
    Claim& operator=(const Claim&) = delete;
    // Raises the claim to `bytes` (never lowers it), waiting as above.
    void grow_to(std::uint64_t bytes);

   private:
    FlightBudget& budget_;
    std::uint64_t held_ = 0;
  };

  std::uint64_t peak_claimed() const;  // the most bytes claimed at once
  std::size_t waits() const;           // claims that had to wait

 private:
  const std::uint64_t bytes_;
  mutable std::mutex mutex_;
  std::condition_variable released_;
  std::uint64_t claimed_ = 0, peak_ = 0;
  std::size_t active_ = 0, waiting_ = 0, waits_ = 0;
};

}  // namespace ishape
