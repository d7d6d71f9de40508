#ifndef MIRAGE_CLIENT_RENDER_SCENE_LAYERS_H_
#define MIRAGE_CLIENT_RENDER_SCENE_LAYERS_H_

#include "client/render/canvas.h"
#include "client/render/scene_renderer.h"
#include "client/render/view_transform.h"

namespace mirage::render {

// The data layers of one panel. Each draws robot-frame geometry through 'view' and assumes
// the caller clipped to the plot. Sizes of marks are pixels; geometry is metres.

inline constexpr int kFootprintEvery = 10;  // outline every n-th box of the swept footprint
inline constexpr int kRayEvery = 20;        // faint ray every n-th beam of the LfH scan
inline constexpr double kLocalGoalArrowM = 1.5;
inline constexpr double kNoReturnLanePx = 5.0;  // spacing of the sampled scans' no-return rings

// True when 'range' (metres) is the sensor limit, i.e. the beam saw nothing.
bool IsNoReturn(float range, double range_max);

// Most constrained: the disc of range_max around the sensor, filled as obstacle. The swept
// footprint drawn on top carves C*_free out of it.
void DrawObstacleDisc(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p);
// The union of the swept footprint's boxes, filled and outlined along its boundary only.
void DrawSweptFootprint(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p);
// The range_max circle and the two edges of the field of view, dashed.
void DrawSensorRange(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p);
// Thin outlines of every kFootprintEvery-th box of the swept footprint, and of the last one.
void DrawFootprintsAlongPlan(Canvas& canvas, const ViewTransform& view,
                             const HallucinationPanel& p);
// Most constrained: faint rays every kRayEvery-th beam, then every beam's end point at
// scan.exits.exit (dots; rings where the beam has no return).
void DrawScan(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p);
// Minimal: the min (exits.exit) and max (max_range) envelopes as polylines of beam end points,
// faint where both ends have no return.
void DrawEnvelopes(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p);
// Minimal: the end points of each sampled scan, one colour per scan (cycling); beams without
// return as rings in lane k (k * kNoReturnLanePx px) outside the range circle.
void DrawSampledScans(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p);
// Minimal: the walls as thick lines and the points as filled discs.
void DrawMinimalSet(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p);
// The local goal direction as a kLocalGoalArrowM arrow from the robot origin.
void DrawLocalGoal(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p);
// The plan polyline with an arrowhead near its start (the direction of travel) and a dot at
// its end.
void DrawPlan(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p);
// The footprint at c_t (bold) and the sensor at lidar.mount.
void DrawRobotAndSensor(Canvas& canvas, const ViewTransform& view, const HallucinationPanel& p);

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_SCENE_LAYERS_H_
