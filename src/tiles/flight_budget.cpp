#include "ishape/tiles/flight_budget.h"

#include <algorithm>

namespace ishape {

FlightBudget::Claim::Claim(FlightBudget& budget, std::uint64_t bytes) : budget_(budget) {
  {
    const std::lock_guard<std::mutex> lock(budget_.mutex_);
    ++budget_.active_;
  }
  if (bytes > 0) grow_to(bytes);
}

FlightBudget::Claim::~Claim() {
  {
    const std::lock_guard<std::mutex> lock(budget_.mutex_);
    budget_.claimed_ -= held_;
    --budget_.active_;
  }
  budget_.released_.notify_all();
}

void FlightBudget::Claim::grow_to(std::uint64_t bytes) {
  if (bytes <= held_) return;
  const std::uint64_t more = bytes - held_;
  std::unique_lock<std::mutex> lock(budget_.mutex_);
  // Waits while the claim does not fit and another tile in flight is not waiting (it will end, or
  // wait itself, and then this one is woken).
  bool counted = false;
  while (budget_.claimed_ + more > budget_.bytes_ && budget_.waiting_ + 1 < budget_.active_) {
    if (!counted) ++budget_.waits_, counted = true;
    ++budget_.waiting_;
    budget_.released_.wait(lock);
    --budget_.waiting_;
  }
  budget_.claimed_ += more;
  budget_.peak_ = std::max(budget_.peak_, budget_.claimed_);
  held_ = bytes;
}

std::uint64_t FlightBudget::peak_claimed() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return peak_;
}

std::size_t FlightBudget::waits() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return waits_;
}

}  // namespace ishape
