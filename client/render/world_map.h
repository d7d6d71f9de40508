#ifndef MIRAGE_CLIENT_RENDER_WORLD_MAP_H_
#define MIRAGE_CLIENT_RENDER_WORLD_MAP_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/render/style.h"
#include "core/sim/barn_world.h"
#include "core/sim/episode.h"
#include "core/sim/robot_outline.h"

namespace mirage::render {

// Trajectory colours by outcome.
inline constexpr Colour kSuccessColour = Rgb(0x1f77b4);
inline constexpr Colour kCollisionColour = Rgb(0xd62728);
inline constexpr Colour kTimeoutColour = Rgb(0xff7f0e);

// One run to draw on a world map.
struct WorldMapRun {
  std::string label;                           // e.g. "seed 3"
  const sim::EpisodeResult* result = nullptr;  // not owned; outlives the call
};

// Picture settings: the image width in pixels (SVG: points; the height follows the world's
// shape), a title above the map when not empty, and the collision outline drawn at the start and
// where a run collided.
struct WorldMapOptions {
  int width_px = 1400;
  std::string title;
  sim::RobotOutline collision_outline = sim::JackalOutline(sim::OutlineKind::kJackal);
};

// Draws a BARN world to 'path' (PNG for ".png", SVG for ".svg") in the world frame, turned so
// that the robot drives left to right: +y (metres) along the page, +x down it. Shows the
// cylinders, the start pose (collision outline and heading), the goal with its tolerance circle,
// and each run's trajectory coloured by outcome (success, collision, timeout) ending in a
// marker (the box where it collided), with a legend, metre ticks and one caption line per run
// with its outcome, BARN time and score. Written atomically. InvalidArgument for an unknown
// extension, a width outside [200, 32767] or a run without a result.
absl::Status RenderWorldMap(const std::string& path, const sim::BarnWorld& world,
                            const std::vector<WorldMapRun>& runs, const WorldMapOptions& options);

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_WORLD_MAP_H_
