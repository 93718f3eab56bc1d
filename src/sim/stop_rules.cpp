#include "stop_rules.hpp"

namespace limbmatch::detail {

std::optional<StopDecision> stop_after_events(const Scenario& sc, std::size_t events, bool contact,
                                              double t) {
  const auto n = static_cast<long>(events);
  if (contact && sc.stop.first_contact)
    return StopDecision{SimStatus::first_contact, "stopped at the first foot contact"};
  if (sc.stop.after_events > 0 && n >= sc.stop.after_events)
    return StopDecision{SimStatus::event_count, "stopped after " + std::to_string(n) + " events"};
  if (n >= sc.max_events)
    return StopDecision{SimStatus::event_cap,
                        "event cap of " + std::to_string(sc.max_events) +
                            " events reached at t = " + std::to_string(t) +
                            " s (chattering or a cascade of impacts)"};
  return std::nullopt;
}

}  // namespace limbmatch::detail
