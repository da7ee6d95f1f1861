// Piecewise constant-rate motor profiles (Fig. 1E, 2B).
#include "actuation.h"

#include <algorithm>
#include <cmath>

#include "errors.h"

namespace selfright::model {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

ProfileSegment Move(double t0, double t1, double a0, double a1) {
  return ProfileSegment{t0, t1, a0, a1, (a1 - a0) / (t1 - t0), true};
}
ProfileSegment Hold(double t0, double t1, double a) {
  return ProfileSegment{t0, t1, a, a, 0.0, false};
}
}  // namespace

AngleSchedule::AngleSchedule(std::vector<ProfileSegment> segments)
    : segments_(std::move(segments)) {
  SELFRIGHT_DEMAND(!segments_.empty());
}

std::size_t AngleSchedule::Find(double t) const {
  // Last segment with t0 <= t (segments are contiguous and sorted).
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double tt, const ProfileSegment& s) { return tt < s.t0; });
  if (it == segments_.begin()) return 0;
  return static_cast<std::size_t>(it - segments_.begin()) - 1;
}

double AngleSchedule::Angle(double t) const {
  const ProfileSegment& s = segments_[Find(t)];
  if (s.rate == 0.0 || !std::isfinite(s.t1)) return s.angle0 + s.rate * (t - s.t0);
  // Interpolate between both ends so the angle at t1 is exactly angle1.
  const double u = (t - s.t0) / (s.t1 - s.t0);
  return s.angle0 + (s.angle1 - s.angle0) * u;
}

double AngleSchedule::Rate(double t) const { return segments_[Find(t)].rate; }

namespace {
/// Angle with the convention that the robot is at rest before t = 0.
double AngleAtRestBefore(const AngleSchedule& s, double t) {
  return t < 0.0 ? s.segments().front().angle0 : s.Angle(t);
}
}  // namespace

double AngleSchedule::Integral(double t) const {
  if (t <= 0.0) return segments_.front().angle0 * t;
  double sum = 0.0;
  for (const ProfileSegment& s : segments_) {
    if (s.t0 >= t) break;
    const double end = std::min(t, s.t1), d = end - s.t0;
    sum += s.angle0 * d + 0.5 * s.rate * d * d;
  }
  return sum;
}

double AngleSchedule::RampedAngle(double t, double ramp) const {
  if (ramp <= 0.0) return Angle(t);
  return (Integral(t + 0.5 * ramp) - Integral(t - 0.5 * ramp)) / ramp;
}

double AngleSchedule::RampedRate(double t, double ramp) const {
  if (ramp <= 0.0) return Rate(t);
  return (AngleAtRestBefore(*this, t + 0.5 * ramp) - AngleAtRestBefore(*this, t - 0.5 * ramp)) /
         ramp;
}

double AngleSchedule::RampedAcceleration(double t, double ramp) const {
  if (ramp <= 0.0) return 0.0;
  const auto rate = [&](double u) { return u < 0.0 ? 0.0 : Rate(u); };  // at rest before t = 0
  return (rate(t + 0.5 * ramp) - rate(t - 0.5 * ramp)) / ramp;
}

double AngleSchedule::RateBefore(double t) const {
  const std::size_t i = Find(t);
  if (segments_[i].t0 == t && i > 0) return segments_[i - 1].rate;
  if (segments_[i].t0 == t) return 0.0;  // before the first segment everything is at rest
  return segments_[i].rate;
}

double AngleSchedule::NextBreakpoint(double t) const {
  for (std::size_t i = Find(t); i < segments_.size(); ++i) {
    if (segments_[i].t1 > t) return segments_[i].t1;
  }
  return kInf;
}

void AngleSchedule::ReplaceFrom(double t, const std::vector<ProfileSegment>& tail) {
  SELFRIGHT_DEMAND(!tail.empty() && tail.front().t0 == t);
  const std::size_t i = Find(t);
  segments_.resize(i + 1);
  if (segments_[i].t0 == t) {
    segments_.pop_back();
  } else {
    ProfileSegment& s = segments_[i];
    s.angle1 = Angle(t);
    s.t1 = t;
  }
  segments_.insert(segments_.end(), tail.begin(), tail.end());
}

ActuationProfile::ActuationProfile(const ActuationParams& act, const TrialPoint& point,
                                   bool hold_after_first_stroke, bool wait_for_control,
                                   const std::vector<double>& cycle_periods)
    : act_(act),
      point_(point),
      single_stroke_(hold_after_first_stroke),
      waiting_(wait_for_control) {
  // Wings (Fig. 2B, blue): start at phase * T_leg (Fig. 1E caption), open at constant speed to
  // A_W, hold, close at constant speed, rest closed until the next cycle (repeated attempts) or
  // for ever.
  const double a_w = point.wing_amplitude;
  double t_open = point.phase * act.leg_period;
  std::vector<ProfileSegment> w;
  for (std::size_t k = 0; k <= cycle_periods.size(); ++k) {
    const double rest_from = cycles_.empty() ? 0.0 : cycles_.back().t_close_end;
    // A period of exactly MinWingCycle may land a rounding error before the closing's end.
    constexpr double kCycleSlack = 1e-9;  // s
    SELFRIGHT_DEMAND(t_open >= rest_from - kCycleSlack);
    WingCycle c;
    c.t_start = std::max(t_open, rest_from);
    c.t_stop = c.t_start + a_w / act.wing_opening_speed;
    c.t_close_start = c.t_stop + act.wing_hold;
    c.t_close_end = c.t_close_start + a_w / act.wing_closing_speed;
    if (c.t_start > rest_from) w.push_back(Hold(rest_from, c.t_start, 0.0));
    w.push_back(Move(c.t_start, c.t_stop, 0.0, a_w));
    if (act.wing_hold > 0.0) w.push_back(Hold(c.t_stop, c.t_close_start, a_w));
    w.push_back(Move(c.t_close_start, c.t_close_end, a_w, 0.0));
    cycles_.push_back(c);
    if (k < cycle_periods.size()) t_open += cycle_periods[k];
  }
  t_wing_start_ = cycles_.front().t_start;
  t_wing_stop_ = cycles_.front().t_stop;
  t_close_start_ = cycles_.front().t_close_start;
  t_close_end_ = cycles_.front().t_close_end;
  // The attempt ends when the (last) wings are closed again (the body is back on the ground).
  t_end_ = cycles_.back().t_close_end;
  w.push_back(Hold(t_end_, kInf, 0.0));
  wing_ = AngleSchedule(std::move(w));

  // Leg (Fig. 2B, red): at t = 0 it is at 0 in the middle of its first stroke toward +A_L, so the
  // first piece is a half stroke; then hold, full stroke to the other side, hold, ...
  leg_ = AngleSchedule(
      LegSequence(0.0, 0.0, act.leg_first_direction, 0.5 * act.leg_stroke_duration, false));
  RebuildStrokes();
  if (single_stroke_ || waiting_) {
    // Cut the schedule at the first stroke's stop (single stroke) or at the first stroke that
    // would start after wing stop (control waits for a collision instead).
    const int k = first_stroke();
    double cut = kInf;
    double angle = 0.0;
    if (waiting_) {
      for (const LegStroke& s : strokes_) {
        if (s.t_start > t_wing_stop_) {
          cut = s.t_start;
          break;
        }
      }
    }
    if (single_stroke_ && k >= 0) cut = std::min(cut, strokes_[static_cast<std::size_t>(k)].t_stop);
    if (std::isfinite(cut)) {
      angle = leg_.Angle(cut);
      leg_.ReplaceFrom(cut, {Hold(cut, kInf, angle)});
      RebuildStrokes();
    }
  }
}

std::vector<ProfileSegment> ActuationProfile::LegSequence(double t, double from_angle,
                                                          double direction,
                                                          double first_stroke_duration,
                                                          bool only_one) const {
  const double a_l = point_.leg_amplitude;
  std::vector<ProfileSegment> seq;
  double target = direction * a_l;
  double t_cur = t;
  double stroke = first_stroke_duration;
  double angle = from_angle;
  // Generate strokes until past the end of the attempt; the last piece is an infinite hold.
  const double horizon = t_end_;
  while (true) {
    seq.push_back(Move(t_cur, t_cur + stroke, angle, target));
    t_cur += stroke;
    angle = target;
    if (only_one || t_cur >= horizon) break;
    const double t_hold_end = t_cur + act_.leg_hold;
    if (act_.leg_hold > 0.0) seq.push_back(Hold(t_cur, t_hold_end, angle));
    t_cur = t_hold_end;
    if (t_cur >= horizon) break;
    target = -target;
    stroke = act_.leg_stroke_duration;
  }
  seq.push_back(Hold(t_cur, kInf, angle));
  return seq;
}

void ActuationProfile::RebuildStrokes() {
  strokes_.clear();
  int index = 0;
  for (const ProfileSegment& s : leg_.segments()) {
    if (s.stroke && s.t0 < t_end_) {
      strokes_.push_back(LegStroke{index++, s.t0, s.t1});
    }
  }
}

double ActuationProfile::NextBreakpoint(double t) const {
  return std::min(wing_.NextBreakpoint(t), leg_.NextBreakpoint(t));
}

int ActuationProfile::CycleAt(double t) const {
  int k = 0;
  for (std::size_t i = 1; i < cycles_.size(); ++i) {
    if (cycles_[i].t_start <= t) k = static_cast<int>(i);
  }
  return k;
}

int ActuationProfile::first_stroke() const {
  for (std::size_t i = 0; i < strokes_.size(); ++i) {
    if (strokes_[i].t_stop > t_wing_stop_) return static_cast<int>(i);
  }
  return -1;
}

bool ActuationProfile::LegHolding(double t) const {
  for (const LegStroke& s : strokes_) {
    if (t >= s.t_start && t < s.t_stop) return false;
  }
  return true;
}

void ActuationProfile::StartLegStrokeAt(double t) {
  SELFRIGHT_DEMAND(LegHolding(t));
  waiting_ = false;
  const double angle = leg_.Angle(t);
  // Toward the other extreme; from 0 (leg never moved) in the first stroke's direction.
  const double direction = angle > 0.0 ? -1.0 : angle < 0.0 ? 1.0 : act_.leg_first_direction;
  const double a_l = point_.leg_amplitude;
  // The stroke keeps its speed 2 A_L / T_stroke, so a stroke from 0 lasts half as long.
  const double duration =
      a_l > 0.0 ? act_.leg_stroke_duration * std::abs(direction * a_l - angle) / (2.0 * a_l)
                : act_.leg_stroke_duration;
  leg_.ReplaceFrom(t, LegSequence(t, angle, direction, duration, single_stroke_));
  RebuildStrokes();
}

}  // namespace selfright::model
