// Prescribed motor profiles shared by both runners: piecewise-constant-rate angle schedules with
// explicit breakpoints (Xuan & Li, Fig. 1E and 2B). Pure functions of time; the only runtime
// change is the Sec. VI control, which re-times the leg from a given instant.
#pragma once

#include <limits>
#include <vector>

#include "experiment.h"

namespace selfright::model {

/// One constant-rate piece: angle goes linearly from angle0 at t0 to angle1 at t1.
struct ProfileSegment {
  double t0 = 0.0;
  double t1 = std::numeric_limits<double>::infinity();
  double angle0 = 0.0;  ///< rad
  double angle1 = 0.0;  ///< rad (equal to angle0 for a hold)
  double rate = 0.0;    ///< rad/s, (angle1 - angle0) / (t1 - t0), 0 for a hold
  bool stroke = false;  ///< a motor move (start, rotation, stop), even at zero amplitude
};

/// A contiguous list of segments from t = 0; the last one is a hold that lasts forever.
class AngleSchedule {
 public:
  AngleSchedule() = default;
  explicit AngleSchedule(std::vector<ProfileSegment> segments);

  double Angle(double t) const;
  /// Rate on the segment that contains t (right-continuous: at a breakpoint, the new rate).
  double Rate(double t) const;
  /// Rate just before t (left limit).
  double RateBefore(double t) const;
  /// Integral of the angle from 0 to t (rad s); before t = 0 the angle is the first segment's
  /// start angle (at rest).
  double Integral(double t) const;
  /// The profile smoothed by a centred box of width `ramp` (s): every rate change becomes a
  /// linear ramp over `ramp`, amplitudes and mean timing are kept. ramp = 0 is the profile.
  double RampedAngle(double t, double ramp) const;
  double RampedRate(double t, double ramp) const;
  /// Acceleration of the ramped profile: the rate change across the box over its width
  /// (piecewise constant); 0 for ramp = 0, whose rate changes are impulsive.
  double RampedAcceleration(double t, double ramp) const;
  /// First breakpoint strictly after t (infinity when none).
  double NextBreakpoint(double t) const;
  const std::vector<ProfileSegment>& segments() const { return segments_; }
  /// Drops everything from t on and continues with `tail` (whose first t0 must be t).
  void ReplaceFrom(double t, const std::vector<ProfileSegment>& tail);

 private:
  std::size_t Find(double t) const;
  std::vector<ProfileSegment> segments_;
};

/// A leg stroke: motor start, constant-rate rotation, motor stop (Fig. 5B).
struct LegStroke {
  int index = 0;         ///< 0 is the half stroke that starts at t = 0
  double t_start = 0.0;  ///< s
  double t_stop = 0.0;   ///< s
};

/// One wing cycle: opening, hold, closing (s).
struct WingCycle {
  double t_start = 0, t_stop = 0, t_close_start = 0, t_close_end = 0;
};

/// Wing and leg schedules of one trial, with the named instants the energy budget needs.
class ActuationProfile {
 public:
  /// Builds the paper's profiles: leg starts at 0 in the middle of a stroke toward +A_L at t = 0;
  /// wings start opening at phase * T_leg. `hold_after_first_stroke` is --single-stroke;
  /// `wait_for_control` stops new leg strokes after wing stop until StartLegStrokeAt is called
  /// (Sec. VI control). `cycle_periods` (repeated attempts) adds a wing cycle after each period,
  /// the leg oscillating through them; each must be at least MinWingCycle (model/repeated.h).
  ActuationProfile(const ActuationParams& act, const TrialPoint& point,
                   bool hold_after_first_stroke, bool wait_for_control,
                   const std::vector<double>& cycle_periods = {});

  const AngleSchedule& wing() const { return wing_; }
  const AngleSchedule& leg() const { return leg_; }

  /// The first wing cycle's instants (the budget's); t_end is the last cycle's.
  double t_wing_start() const { return t_wing_start_; }
  double t_wing_stop() const { return t_wing_stop_; }  ///< opening stops (Sec. IV.B.i)
  double t_close_start() const { return t_close_start_; }
  double t_close_end() const { return t_close_end_; }
  double t_end() const { return t_end_; }  ///< end of the attempt: wings closed again
  /// Every wing cycle, in time order (one unless repeated).
  const std::vector<WingCycle>& cycles() const { return cycles_; }
  /// Index of the cycle that started last at or before t (0 before the first).
  int CycleAt(double t) const;

  /// Next instant after t where any motor rate may change (infinity when none).
  double NextBreakpoint(double t) const;
  /// Leg strokes in time order (only those that start before t_end).
  const std::vector<LegStroke>& strokes() const { return strokes_; }
  /// Index into strokes() of the budget's "first leg stroke" (Sec. V.B): the one running when
  /// wing opening stops, else the first after it; -1 if none starts before t_end.
  int first_stroke() const;
  /// True when the leg is holding (not mid-stroke) at t.
  bool LegHolding(double t) const;
  /// Sec. VI control: starts a stroke at t from the current extreme toward the other one, then
  /// continues periodically (or holds after it when single-stroke). Requires LegHolding(t).
  void StartLegStrokeAt(double t);
  bool waiting_for_control() const { return waiting_; }

 private:
  std::vector<ProfileSegment> LegSequence(double t, double from_angle, double direction,
                                          double first_stroke_duration, bool only_one) const;
  void RebuildStrokes();

  ActuationParams act_;
  TrialPoint point_;
  bool single_stroke_ = false;
  bool waiting_ = false;
  AngleSchedule wing_, leg_;
  double t_wing_start_ = 0, t_wing_stop_ = 0, t_close_start_ = 0, t_close_end_ = 0, t_end_ = 0;
  std::vector<WingCycle> cycles_;
  std::vector<LegStroke> strokes_;
};

}  // namespace selfright::model
