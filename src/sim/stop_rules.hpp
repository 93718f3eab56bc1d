// When a swing stops by the scenario's rules after an event (internal to the
// simulation layer).
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "limbmatch/sim/scenario.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace limbmatch::detail {

struct StopDecision {
  SimStatus status = SimStatus::completed;
  std::string message;
};

// After the events of one instant (`events` recorded so far, `contact` when a
// foot impact was among them, at time t): first contact, the requested event
// count, or the event cap, in that order; nothing when the swing goes on.
std::optional<StopDecision> stop_after_events(const Scenario& sc, std::size_t events, bool contact,
                                              double t);

}  // namespace limbmatch::detail
