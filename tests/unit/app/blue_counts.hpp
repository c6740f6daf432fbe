// The tests' way to hand a frame's blue points to the vision grid and the
// mover tracker: counted into cells first, as the navigator does
// (app/nav/navigator.cpp, BlueCellCounts).
#pragma once

#include "nav/blue_cells.hpp"
#include "nav/histogram_grid.hpp"
#include "nav/mover_tracker.hpp"

namespace nav_test {

// One counter for all (64 KiB: static, as the navigator's).
inline app::nav::BlueCellCounts& blue_counts() {
    static app::nav::BlueCellCounts counts;
    return counts;
}

inline int add_frame_counted(app::nav::VisionGridUpdater& updater, app::nav::HistogramGrid& grid,
                             const app::nav::VisionGridConfig& config, double camera_x_m, double camera_y_m,
                             const app::nav::FloorPoint* points, int count) {
    blue_counts().count(camera_x_m, camera_y_m, points, count);
    return updater.add_frame(grid, config, blue_counts());
}

inline void observe_counted(app::nav::MoverTracker& tracker, const app::nav::FloorPoint* points, int count,
                            double dt_s, double camera_x_m, double camera_y_m, double heading_rad,
                            const app::nav::CameraFootprint& footprint,
                            const app::nav::HistogramGrid* mapped = nullptr) {
    blue_counts().count(camera_x_m, camera_y_m, points, count);
    tracker.observe(blue_counts(), points, count, dt_s, camera_x_m, camera_y_m, heading_rad, footprint, mapped);
}

}  // namespace nav_test
