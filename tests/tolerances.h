// Named test tolerances, each with its reason (STYLE.md section 10).
#pragma once

namespace selfright::test {

/// J. The accurate integrator runs at rtol 1e-11 / atol 1e-13 over ~1 s; its energy errors are
/// ~1e-12 J, so 1e-9 J (the bound) leaves over two orders of margin for platform round-off.
inline constexpr double kLedgerJ = 1e-9;
/// Relative. Closed-form algebra in double precision (a few operations): round-off level.
inline constexpr double kAlgebraRel = 1e-12;
/// s. Event isolation is configured to 1e-12 s; integration error of the flight is zero (closed
/// form), so 1e-9 s (the bound) is the contract.
inline constexpr double kEventTimeS = 1e-9;
/// m. Depth of a striking tip below the ground at its collision: isolation to 1e-12 s at tip
/// speeds below 1 m/s puts it within 1e-12 m of the guard (1e-13 m below the ground), plus the
/// integrator's position error (~1e-12 m); 1e-11 m is ten times that and a tenth of the 1e-9 R
/// contact height band. Accepting the first crossed state off the step's interpolant left tips up
/// to 7e-10 m deep.
inline constexpr double kCollisionDepthM = 1e-11;
/// Relative. A small-angle (1e-3 rad) pendulum period differs from the linear one by ~theta^2/16
/// = 6e-8; the integrator adds ~1e-10.
inline constexpr double kSmallAnglePeriodRel = 1e-6;

}  // namespace selfright::test
