// Planar kinematics, mass matrix and energy of the template (Fig. 2A, Sec. IV) at one instant.
#pragma once

#include <Eigen/Dense>
#include <array>

#include "model/experiment.h"
#include "model/frames.h"

namespace selfright::tmpl {

using Vec2 = Eigen::Vector2d;  ///< (x, z)
using Vec3 = Eigen::Vector3d;  ///< generalized (x_B, z_B, phi)
using Mat3 = Eigen::Matrix3d;
using Jac = Eigen::Matrix<double, 2, 3>;

/// Prescribed motor state at one instant (from model::ActuationProfile).
struct Drive {
  double theta_w = 0, omega_w = 0;  ///< wing angle (rad) and rate (rad/s)
  double theta_l = 0, omega_l = 0;  ///< leg angle (rad) and rate (rad/s)
};

/// y-component of the planar cross product a x b with a, b in the x-z plane: a_z b_x - a_x b_z.
/// Positive is clockwise as drawn (rotation about +y into the page).
inline double CrossY(const Vec2& a, const Vec2& b) { return a.y() * b.x() - a.x() * b.y(); }

/// A wing tip's kinematics: p = p_B + s R (cos b, -sin b), b = phi + s theta_W.
struct TipKinematics {
  Vec2 p, v;  ///< position and velocity in W
  Jac J;      ///< dp/dq
  Vec2 d;     ///< velocity not from qdot: v = J qdot + d (wing motor)
  Vec2 c;     ///< acceleration bias: a = J qddot + c (between motor events)
  Vec2 r_BT;  ///< tip relative to B
};

/// Everything the dynamics needs at (q, qdot, drive).
struct Kinematics {
  Vec3 q, qd;
  Vec2 p_B, v_B;
  Vec2 p_L, v_L, r_BL;
  Jac J_L;
  Vec2 b_L;  ///< leg velocity not from qdot: v_L = J_L qdot + b_L
  Vec2 c_L;  ///< leg acceleration bias (centripetal), a_L = J_L qddot + c_L
  std::array<TipKinematics, 2> tip;
  Mat3 mass;      ///< generalized mass matrix
  Vec3 h;         ///< generalized gravity + leg centripetal force: mass qddot = h + sum J^T lambda
  Vec2 p_C, v_C;  ///< centre of mass
};

Kinematics CalcKinematics(const model::RobotParams& robot, const Vec3& q, const Vec3& qd,
                          const Drive& drive);

double CalcKineticEnergy(const model::RobotParams& robot, const Kinematics& k);
double CalcPotentialEnergy(const model::RobotParams& robot, const Kinematics& k);

/// Generalized momentum p = dT/dqdot (includes the leg motor's share).
Vec3 CalcGeneralizedMomentum(const model::RobotParams& robot, const Kinematics& k);

/// Angular momentum about a point A in the plane (y component), as in Eq. 20.
double CalcAngularMomentumAbout(const model::RobotParams& robot, const Kinematics& k,
                                const Vec2& p_A);

}  // namespace selfright::tmpl
