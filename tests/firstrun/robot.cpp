// The firmware side of the first policy (README.md, "First policy in five minutes"): the
// generated header and the header-only runtime, nothing else. One step per control tick.
#include <cstdio>

#include "fatigue.hpp"

int main() {
  fatigue::Runtime robot;  // starts at the policy's start node
  std::printf("start: %s\n", robot.action() == fatigue::Action::follow ? "follow" : "assist");
  const fatigue::Observation seen[] = {fatigue::Observation::slip0, fatigue::Observation::slip1,
                                       fatigue::Observation::slip1, fatigue::Observation::slip0};
  for (fatigue::Observation z : seen) {
    const fatigue::Action a = robot.step(z);  // the observation in, the action to take out
    std::printf("%s -> %s\n", z == fatigue::Observation::slip1 ? "slip" : "no slip",
                a == fatigue::Action::follow ? "follow" : "assist");
  }
  return robot.last_step_ok() ? 0 : 1;
}
