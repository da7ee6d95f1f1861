// Planar kinematics of the template; see frames.h for the geometry.
#include "kinematics.h"

#include <cmath>

namespace selfright::tmpl {

Kinematics CalcKinematics(const model::RobotParams& robot, const Vec3& q, const Vec3& qd,
                          const Drive& drive) {
  Kinematics k;
  k.q = q;
  k.qd = qd;
  const double R = robot.wing_length, r = robot.leg_length, M = robot.body_mass, m = robot.leg_mass;
  const double phi = q.z(), phid = qd.z();
  k.p_B = Vec2(q.x(), q.y());
  k.v_B = Vec2(qd.x(), qd.y());

  // Leg mass (eqs. 5-6): p_L = p_B + r (sin psi, cos psi), psi = phi + theta_L.
  const double psi = phi + drive.theta_l, psid = phid + drive.omega_l;
  const Vec2 l1(r * std::cos(psi), -r * std::sin(psi));   // dp_L / dpsi
  const Vec2 l2(-r * std::sin(psi), -r * std::cos(psi));  // d2p_L / dpsi2
  k.r_BL = Vec2(r * std::sin(psi), r * std::cos(psi));
  k.p_L = k.p_B + k.r_BL;
  k.J_L << 1, 0, l1.x(), 0, 1, l1.y();
  k.b_L = l1 * drive.omega_l;
  k.v_L = k.J_L * qd + k.b_L;
  k.c_L = l2 * psid * psid;

  // Wing tips: p_T = p_B + s R (cos b, -sin b), b = phi + s theta_W (frames.h).
  for (int i = 0; i < 2; ++i) {
    const double s = model::TipSign(static_cast<model::Tip>(i));
    const double b = phi + s * drive.theta_w, bd = phid + s * drive.omega_w;
    const Vec2 e1(-s * R * std::sin(b), -s * R * std::cos(b));  // dp_T / db
    const Vec2 e2(-s * R * std::cos(b), s * R * std::sin(b));   // d2p_T / db2
    TipKinematics& t = k.tip[static_cast<std::size_t>(i)];
    t.r_BT = Vec2(s * R * std::cos(b), -s * R * std::sin(b));
    t.p = k.p_B + t.r_BT;
    t.J << 1, 0, e1.x(), 0, 1, e1.y();
    t.d = e1 * (s * drive.omega_w);
    t.v = t.J * qd + t.d;
    t.c = e2 * bd * bd;
  }

  // Mass matrix: M on the body point, m on the leg point, I_B on the roll (Sec. III approx. 1).
  k.mass.setZero();
  k.mass(0, 0) = M;
  k.mass(1, 1) = M;
  k.mass += m * k.J_L.transpose() * k.J_L;
  k.mass(2, 2) += robot.body_roll_inertia;
  const Vec2 g(0.0, -robot.gravity);
  k.h = Vec3(0.0, -M * robot.gravity, 0.0) + m * k.J_L.transpose() * (g - k.c_L);

  k.p_C = (M * k.p_B + m * k.p_L) / (M + m);
  k.v_C = (M * k.v_B + m * k.v_L) / (M + m);
  return k;
}

double CalcKineticEnergy(const model::RobotParams& robot, const Kinematics& k) {
  return 0.5 * robot.body_mass * k.v_B.squaredNorm() + 0.5 * robot.leg_mass * k.v_L.squaredNorm() +
         0.5 * robot.body_roll_inertia * k.qd.z() * k.qd.z();
}

double CalcPotentialEnergy(const model::RobotParams& robot, const Kinematics& k) {
  return robot.gravity * (robot.body_mass * k.p_B.y() + robot.leg_mass * k.p_L.y());
}

Vec3 CalcGeneralizedMomentum(const model::RobotParams& robot, const Kinematics& k) {
  return k.mass * k.qd + robot.leg_mass * k.J_L.transpose() * k.b_L;
}

double CalcAngularMomentumAbout(const model::RobotParams& robot, const Kinematics& k,
                                const Vec2& p_A) {
  return robot.body_mass * CrossY(k.p_B - p_A, k.v_B) +
         robot.leg_mass * CrossY(k.p_L - p_A, k.v_L) + robot.body_roll_inertia * k.qd.z();
}

}  // namespace selfright::tmpl
