#ifndef MIRAGE_CORE_PLANNING_DWA_SCORING_H_
#define MIRAGE_CORE_PLANNING_DWA_SCORING_H_

// The DWA planner's last stages (dwa_planner.cc only): scoring and ranking the admissible
// samples, picking the best one that can stop in view of the scan, and the recovery when none
// is left.

#include "absl/strings/string_view.h"
#include "core/planning/dwa_geometry.h"
#include "core/planning/dwa_planner.h"
#include "core/planning/dwa_rollouts.h"
#include "core/planning/planner.h"

namespace mirage::planning::dwa_internal {

// Scores scr.admissible (each term normalised over them, then weighted) into scr.score, and
// orders them best first into scr.order.
void RankCandidates(const DwaConfig& cfg, const Targets& targets, const DynamicWindow& window,
                    Scratch& scr);

// The first candidate in scr.order whose stopping path lies in view of the scan; null if none.
const Candidate* FirstInView(const DwaConfig& cfg, const Scan& scan, const Box& box,
                             const Scratch& scr);

// Recovery, when no sample is admissible: brake along the arc, turn towards the local goal or
// stop. Sets out's command, mode and reason ('why' and what it did).
void Recover(const DwaConfig& cfg, const DynamicWindow& window, const Box& box,
             const FootprintTest& test, double origin_clearance, Vec2 local_goal,
             absl::string_view why, PlanOutput* out);

}  // namespace mirage::planning::dwa_internal

#endif  // MIRAGE_CORE_PLANNING_DWA_SCORING_H_
