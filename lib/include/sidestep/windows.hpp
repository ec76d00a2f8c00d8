// Window placement (docs/algorithm.md section 7).
//
// The pre-designed motion is scanned on the N-sample grid; each maximal run of samples with
// clearance < a (the tip's, and with link collisions every capsule's) is a hazard interval [t_s, t_e] with its least-clearance sample t_c.
//   centred (default): duration max(T_w, 1.2 (t_e - t_s)), centred on t_c, shifted (not shrunk)
//                      into [0, T]; [0, T] if longer than T.
//   on_entry (paper):  starts at t_s and lasts T_w (shifted back inside [0, T] if needed).
// Windows that would overlap are merged into one that covers both. An end point closer than a
// makes the problem infeasible: no window moves q(0) or q(T).
#pragma once

#include "sidestep/grid_scan.hpp"
#include "sidestep/settings.hpp"
#include "sidestep/trajectory.hpp"

namespace sidestep {

template <typename Scalar>
struct HazardInterval {
  int first = 0;   // sample index of t_s
  int last = 0;    // sample index of t_e
  int closest = 0; // sample index of t_c
};

// The scan's figures in kScanBlocks blocks of consecutive samples (block b: samples
// [b size, (b + 1) size), size = scan_block_size(N); a segment or interval belongs to the block
// of its later sample), so that the planner's last check re-scans only the blocks a new window
// changes.

template <typename Scalar>
struct ScanBlocks {
  int size = 1;   // samples per block
  int count = 0;  // blocks used
  Scalar length[kScanBlocks] = {};
  Scalar min_clearance[kScanBlocks] = {};
  Scalar certified_clearance[kScanBlocks] = {};
  bool within_limits[kScanBlocks] = {};
};

// One placed window and the hazard it is for (merged hazards: the deepest of them).
template <typename Scalar>
struct PlacedWindow {
  Scalar start = Scalar(0);
  Scalar duration = Scalar(0);
  int closest = 0;                        // least-clearance sample
  Scalar closest_clearance = Scalar(0);   // and its clearance (the certified one for an interval)
  Scalar end() const { return start + duration; }
};

template <typename Scalar, int MaxWindows>
struct WindowPlacement {
  Status status = Status::ok;
  int count = 0;
  PlacedWindow<Scalar> window[static_cast<std::size_t>(MaxWindows)];
  int hazards = 0;                    // hazard intervals found (before merging)
  Scalar min_clearance = Scalar(0);   // of the pre-designed path
  Scalar certified_clearance = Scalar(0);  // its lower bound between the samples too
  Scalar path_length = Scalar(0);     // of the pre-designed path (it is scanned anyway)
};

namespace detail {

template <typename Scalar>
void window_for_hazard(const SampleGrid<Scalar>& grid, const HazardInterval<Scalar>& h,
                       const PlannerSettings<Scalar>& s, Scalar& start, Scalar& duration) {
  const Scalar T = grid.duration;
  const Scalar ts = grid.time(h.first), te = grid.time(h.last), tc = grid.time(h.closest);
  if (s.window_policy == WindowPolicy::centred) {
    const Scalar wide = Scalar(1.2) * (te - ts);
    duration = s.window > wide ? s.window : wide;
    start = tc - duration / Scalar(2);
  } else {
    duration = s.window;
    start = ts;
  }
  if (duration >= T) {
    start = Scalar(0);
    duration = T;
    return;
  }
  if (start < Scalar(0)) start = Scalar(0);
  if (start + duration > T) start = T - duration;
}

// The window for a hazard that has just ended, shifted to start at or after min_start and merged
// with the windows before it that it would overlap.
template <typename Scalar, int MaxWindows>
void place_for_hazard(const SampleGrid<Scalar>& grid, const HazardInterval<Scalar>& h,
                      Scalar hazard_min, const PlannerSettings<Scalar>& s, Scalar earliest,
                      Scalar min_start, WindowPlacement<Scalar, MaxWindows>& out) {
  ++out.hazards;
  Scalar ws = Scalar(0), wd = Scalar(0);
  window_for_hazard(grid, h, s, ws, wd);
  if (ws < min_start) {
    ws = min_start;
    if (ws + wd > grid.duration) {
      wd = grid.duration - ws;  // what is left of the motion
      if (!(wd > Scalar(0)) && out.status == Status::ok) out.status = Status::late_detection;
    }
  }
  // Every hazard sample must lie inside its window, or no amplitude can fix it.
  if ((grid.time(h.first) <= ws || grid.time(h.last) >= ws + wd) && earliest > Scalar(0) &&
      out.status == Status::ok)
    out.status = Status::late_detection;
  // Merge with the previous window when they would overlap (hazards come in time order, so
  // only the last window can overlap; a merge can grow it into the one before, so repeat).
  PlacedWindow<Scalar> placed{ws, wd, h.closest, hazard_min};
  while (out.count > 0 && placed.start <= out.window[out.count - 1].end()) {
    const PlacedWindow<Scalar>& before = out.window[out.count - 1];
    if (before.closest_clearance < placed.closest_clearance) {
      placed.closest_clearance = before.closest_clearance;
      placed.closest = before.closest;
    }
    // end(): a window's end time (cppcheck takes any end() for a container's iterator).
    // cppcheck-suppress mismatchingContainerExpression
    const Scalar end = placed.end() > before.end() ? placed.end() : before.end();
    placed.start = placed.start < before.start ? placed.start : before.start;
    placed.duration = end - placed.start;
    --out.count;
  }
  if (out.count >= MaxWindows) {
    if (out.status == Status::ok) out.status = Status::capacity_exceeded;
    return;
  }
  out.window[out.count] = placed;
  ++out.count;
}

}  // namespace detail

// Scans the motion of traj as it stands (with the windows it already has) and places windows
// for its hazards. A sample interval whose two ends keep the clearance but whose certified
// clearance in between (certificate.hpp) does not is a hazard too, at its later sample.
// Replanning passes earliest > 0: a hazard sample before it cannot be helped
// (late_detection), and no new window starts before min_start (>= earliest, after every window
// kept); a window that would is shifted later, never earlier. Writes `out` and `blocks` (the
// same figures block by block, which the planner's last check reads) in place: returned copies
// would sit on the caller's stack. ws: the scan's poses. Out of line: its certifier would
// otherwise sit in the planner's frame, under the optimiser's chain.
template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles>
SIDESTEP_NOINLINE void place_windows(const Robot<Scalar, MaxJoints>& robot,
                   const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                   const ArmBodies<Scalar, MaxJoints>& bodies,
                   const Trajectory<Scalar, MaxJoints, MaxWindows>& traj,
                   const PlannerSettings<Scalar>& s, Scalar earliest, Scalar min_start,
                   ScanWorkspace<Scalar, MaxJoints>& ws, WindowPlacement<Scalar, MaxWindows>& out,
                   ScanBlocks<Scalar>& blocks) {
  out.status = Status::ok;  // field by field: assigning a fresh one would build it on the stack
  out.count = 0;
  out.hazards = 0;
  out.path_length = Scalar(0);
  const SampleGrid<Scalar> grid{s.samples, traj.duration()};
  const Scalar a = s.clearance;
  out.min_clearance = std::numeric_limits<Scalar>::infinity();
  out.certified_clearance = std::numeric_limits<Scalar>::infinity();
  const TrajectoryCertifier<Scalar, MaxJoints, MaxWindows, MaxObstacles> certifier(
      robot, obstacles, bodies, traj, a, ws.certificate);
  HazardInterval<Scalar> h;
  bool in_hazard = false;
  Scalar hazard_min = Scalar(0);
  blocks.size = scan_block_size(grid.samples);
  blocks.count = (grid.samples + blocks.size - 1) / blocks.size;
  for (int b = 0; b < blocks.count; ++b) {
    blocks.length[b] = Scalar(0);
    blocks.min_clearance[b] = blocks.certified_clearance[b] = std::numeric_limits<Scalar>::infinity();
    blocks.within_limits[b] = true;
  }
  scan_grid(robot, obstacles, bodies, traj, certifier, grid, 0, grid.samples, ws,
            [&](const GridPoint<Scalar>& p) {
    const int k = p.k;
    const int b = k / blocks.size;
    blocks.within_limits[b] = blocks.within_limits[b] && p.within_limits;
    Scalar c = p.clearance;  // what the hazard test sees
    if (p.has_interval) {
      out.path_length += p.segment;
      blocks.length[b] += p.segment;
      // An interval whose ends keep a but whose certificate does not is a hazard at its later
      // sample (one with an end below a is a hazard at that end already).
      if (p.previous_clearance >= a && p.clearance >= a && !(p.certified >= a)) c = p.certified;
      if (p.certified < out.certified_clearance) out.certified_clearance = p.certified;
      if (p.certified < blocks.certified_clearance[b]) blocks.certified_clearance[b] = p.certified;
    }
    if (p.clearance < out.min_clearance) out.min_clearance = p.clearance;
    if (p.clearance < blocks.min_clearance[b]) blocks.min_clearance[b] = p.clearance;
    if (c < a) {
      // The end points themselves: no window moves them (a bad last interval still can be).
      if (k == 0 && p.clearance < a && out.status == Status::ok) out.status = Status::start_in_collision;
      if (k == grid.samples - 1 && p.clearance < a && out.status == Status::ok)
        out.status = Status::goal_in_collision;
      if (earliest > Scalar(0) && p.t < earliest && out.status == Status::ok)
        out.status = Status::late_detection;
      if (!in_hazard) {
        in_hazard = true;
        h.first = k;
        h.closest = k;
        hazard_min = c;
      } else if (c < hazard_min) {
        hazard_min = c;
        h.closest = k;
      }
      h.last = k;
    }
    if (in_hazard && (!(c < a) || k == grid.samples - 1)) {
      in_hazard = false;
      detail::place_for_hazard(grid, h, hazard_min, s, earliest, min_start, out);
    }
  });
}

}  // namespace sidestep
