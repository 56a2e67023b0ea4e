// FlightBudget: claims that fit go on, a claim that does not fit waits for a release, and the
// tiles never all wait.
#include "ishape/tiles/flight_budget.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <optional>
#include <thread>

namespace ishape {
namespace {
using namespace std::chrono_literals;

TEST(FlightBudget, ClaimsThatFitGoOnAndALoneClaimLargerThanTheBudgetToo) {
  FlightBudget budget(100);
  {
    FlightBudget::Claim a(budget), b(budget);
    a.grow_to(40);
    b.grow_to(60);
    a.grow_to(30);  // never lowered
  }
  {
    FlightBudget::Claim alone(budget);
    alone.grow_to(500);  // nobody else to wait for
  }
  EXPECT_EQ(budget.waits(), 0u);
  EXPECT_EQ(budget.peak_claimed(), 500u);
}

TEST(FlightBudget, AClaimThatDoesNotFitWaitsUntilAnotherIsReturned) {
  FlightBudget budget(100);
  std::atomic<bool> returned = false;
  std::promise<void> both_in_flight;
  std::optional<FlightBudget::Claim> b;
  std::thread first([&] {
    FlightBudget::Claim a(budget);
    a.grow_to(80);
    both_in_flight.get_future().wait();  // b exists: a is returned 100 ms later
    std::this_thread::sleep_for(100ms);
    returned = true;
  });
  while (budget.peak_claimed() < 80) std::this_thread::sleep_for(1ms);
  b.emplace(budget);
  both_in_flight.set_value();
  b->grow_to(50);  // 130 > 100 while a runs
  EXPECT_TRUE(returned.load()) << "the claim went on while the budget was full";
  first.join();
  EXPECT_EQ(budget.waits(), 1u);
  EXPECT_EQ(budget.peak_claimed(), 80u);
}

TEST(FlightBudget, WhenEveryOtherTileWaitsTheLastOneGoesOn) {
  FlightBudget budget(100);
  FlightBudget::Claim a(budget);
  std::optional<FlightBudget::Claim> b(std::in_place, budget);
  a.grow_to(60);
  b->grow_to(30);
  std::thread first([&] { a.grow_to(80); });  // 110 > 100 while b runs: waits for b
  while (budget.waits() == 0) std::this_thread::sleep_for(1ms);
  b->grow_to(50);  // a waits: b goes on, or both would wait for ever
  EXPECT_EQ(budget.peak_claimed(), 110u);
  b.reset();  // and a goes on
  first.join();
  EXPECT_EQ(budget.waits(), 1u);
  EXPECT_EQ(budget.peak_claimed(), 110u);
}

}  // namespace
}  // namespace ishape
