// What the drivers of a render (render/tile_scheduler.h, the light tracer)
// share across worker threads: the caller's cancel flag and progress
// callback (fsdiff/render.h RenderControl), and the counters summed over
// finished work items.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <mutex>

#include "fsdiff/render.h"
#include "render/diffraction_vertex.h"
#include "render/integrator.h"

namespace fsdiff {

/// One work item's counters (a tile's sample range, a chunk of light rays).
struct WorkCounters {
    RayCounters rays;
    DiffractionCounters diffraction;
    std::uint64_t invalid = 0;  ///< NaN or infinite samples dropped
    std::uint64_t samples = 0;  ///< pixel samples or light rays done
    double sample_max = 0;      ///< largest pixel sample (mean of its channels)
};

class RenderProgress {
  public:
    /// `total`: pixel samples or light rays the render will do.
    RenderProgress(const RenderControl* control, std::uint64_t total)
        : control_(control), total_(total) {}

    /// True once the caller asked to stop or a driver stopped (then stays true).
    bool stop_requested() {
        if (!stopped_.load(std::memory_order_relaxed) && control_ && control_->cancel &&
            control_->cancel->load(std::memory_order_relaxed))
            stopped_ = true;
        return stopped_.load(std::memory_order_relaxed);
    }
    /// A driver left work unfinished.
    void stop() { stopped_ = true; }
    bool stopped() const { return stopped_.load(); }
    /// The pixel samples or light rays of the whole render.
    std::uint64_t total() const { return total_; }

    /// Adds a finished item's counters and reports progress (serialised).
    void finished(const WorkCounters& c) {
        std::lock_guard<std::mutex> lock(mutex_);
        camera_rays_ += c.rays.camera;
        bounce_rays_ += c.rays.bounce;
        shadow_rays_ += c.rays.shadow;
        carried_[0] += c.rays.carried_cell_light;
        carried_[1] += c.rays.carried_paths;
        carried_[2] += c.rays.carried_connections;
        invalid_ += c.invalid;
        c.diffraction.add_to(diffraction_);
        sample_max_ = std::max(sample_max_, c.sample_max);
        if (control_ && control_->progress)
            control_->progress(done_ += c.samples, total_);
    }

    /// Totals, once every worker has finished (no lock: nothing runs then).
    void totals(RenderStats& stats) const {
        stats.camera_rays = camera_rays_;
        stats.bounce_rays = bounce_rays_;
        stats.shadow_rays = shadow_rays_;
        stats.carried_cell_light = carried_[0];
        stats.carried_paths = carried_[1];
        stats.carried_connections = carried_[2];
        stats.invalid_samples = invalid_;
        stats.diffraction_stats = diffraction_;
        stats.sample_max = sample_max_;
    }

  private:
    const RenderControl* control_;
    std::uint64_t total_;
    std::atomic<bool> stopped_{false};
    std::mutex mutex_;  // guards everything below
    std::uint64_t camera_rays_ = 0, bounce_rays_ = 0, shadow_rays_ = 0, invalid_ = 0;
    std::uint64_t done_ = 0;
    double sample_max_ = 0;
    double carried_[3] = {0, 0, 0};
    DiffractionStats diffraction_;
};

}  // namespace fsdiff
