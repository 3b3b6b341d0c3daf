// The world at one tick as an SVG picture: walls, every robot coloured by
// the drive its planner is running, the monitor's interventions ringed.
#pragma once
#include <string>

#include "instinct/world/world.h"

namespace instinct::world {

// What a robot's planner is doing, from its RUNNING drive (or, with none,
// whether it is moving).
enum class Activity { Mating, Avoiding, Exploring, Idle };
Activity activityOf(const World& w, const Robot& r);

std::string snapshotSvg(const World& w, uint64_t seed);
bool writeSnapshot(const World& w, const std::string& path, uint64_t seed = 0);

}  // namespace instinct::world
