// The MuJoCo anchor's scene and step: an MJCF made from the config (body with slide x, slide z
// and hinge y; wings as rods with tip spheres; leg), joint drives as equality constraints whose
// targets follow the ramped profiles, and the work of the drives and of the ground from
// MuJoCo's own constraint forces. Decisions and measurements are in docs/anchor.md.
#include "mujoco_engine.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "model/engines.h"
#include "model/number_format.h"

namespace selfright::mujoco_anchor {

namespace {

using namespace anchor::anchor_names;  // kBody, ..., kParts, kTouchDistance
/// Contacts are listed from this far (the geoms' margin) but act only once the geoms touch (an
/// equal gap: MuJoCo leaves a contact out of the solve while dist >= margin - gap = 0), so
/// listing them changes no force. Without it MuJoCo lists a sphere-plane contact only once it
/// penetrates, and a tip rising a hair above the ground read as a lift-off under the 10 um rule
/// (at (70, 40, 0.5): 337 contact onsets, against 97 with the margin).
constexpr double kListDistance = 1e-3;
const char* kPartName[kParts] = {"body", "wing_left", "wing_right", "leg"};

std::string F(double v) { return model::FormatDouble(v); }

/// MuJoCo reports errors through a global hook that by default prints and exits, and warnings
/// through one that prints and writes MUJOCO_LOG.TXT into the working folder. Errors become
/// exceptions (a trial's numerical fault, never an exit); warnings are read from mjData's
/// counters instead. Installed once, before the first model is loaded.
void InstallHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = [](const char* msg) {
      throw std::runtime_error(std::string("MuJoCo error: ") + msg);
    };
    mju_user_warning = [](const char*) {};
  });
}

/// mj_loadXML keeps its parser's state in globals (mj_saveLastXML reads them): one at a time.
std::mutex& LoadMutex() {
  static std::mutex m;
  return m;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

const char* IntegratorXml(mujoco_anchor::MujocoIntegrator i) {
  switch (i) {
    case mujoco_anchor::MujocoIntegrator::kEuler:
      return "Euler";
    case mujoco_anchor::MujocoIntegrator::kImplicit:
      return "implicit";
  }
  return "Euler";
}
const char* ConeXml(mujoco_anchor::MujocoCone c) {
  switch (c) {
    case mujoco_anchor::MujocoCone::kPyramidal:
      return "pyramidal";
    case mujoco_anchor::MujocoCone::kElliptic:
      return "elliptic";
  }
  return "elliptic";
}
const char* SolverXml(mujoco_anchor::MujocoSolver s) {
  switch (s) {
    case mujoco_anchor::MujocoSolver::kNewton:
      return "Newton";
    case mujoco_anchor::MujocoSolver::kCG:
      return "CG";
    case mujoco_anchor::MujocoSolver::kPGS:
      return "PGS";
  }
  return "Newton";
}

/// The protocol's view of one MuJoCo model and data.
/// The contacts' normal forces (N, summed) and their power (W) at the velocities `jv` of the
/// constraint rows (the step's mean, J v): an elliptic or frictionless contact's first row is its
/// normal; a pyramidal contact's 2 (dim - 1) rows are n +- mu_i t_i, so the normal force is their
/// sum and the normal velocity the mean of its first pair.
struct ContactNormal {
  double force = 0, power = 0;
};
ContactNormal ContactNormals(const mjData* d, const std::vector<mjtNum>& jv) {
  ContactNormal n;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int a = con.efc_address;
    if (a < 0) continue;  // a contact the solver left out
    const auto ua = static_cast<std::size_t>(a);
    if (d->efc_type[a] != mjCNSTR_CONTACT_PYRAMIDAL || con.dim == 1) {
      n.force += d->efc_force[a];
      n.power += d->efc_force[a] * jv[ua];
      continue;
    }
    double f = 0;
    for (int k = 0; k < 2 * (con.dim - 1); ++k) f += d->efc_force[a + k];
    n.force += f;
    n.power += f * 0.5 * (jv[ua] + jv[ua + 1]);
  }
  return n;
}

class MujocoEngine final : public anchor::AnchorEngine {
 public:
  MujocoEngine(const anchor::AnchorTrialSpec& spec, const mujoco_anchor::MujocoSettings& mujoco,
               const anchor::AnchorPose& pose, anchor::PlanarVector gravity)
      : spec_(spec), mujoco_(mujoco) {
    InstallHandlers();
    const std::string xml = ModelXml(spec, mujoco, pose, gravity);
    {
      std::lock_guard<std::mutex> lock(LoadMutex());
      auto vfs = std::make_unique<mjVFS>();
      mj_defaultVFS(vfs.get());
      const char* name = "selfright_robot.xml";
      if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
        throw std::runtime_error("MuJoCo VFS full");
      const int i = mj_findFileVFS(vfs.get(), name);
      std::memcpy(vfs->filedata[i], xml.data(), xml.size());
      char error[1024] = "";
      model_.reset(mj_loadXML(name, vfs.get(), error, sizeof error));
      mj_deleteVFS(vfs.get());
      if (!model_)
        throw std::runtime_error(std::string("MuJoCo could not load the generated model: ") +
                                 error);
    }
    data_.reset(mj_makeData(model_.get()));
    mj_resetDataKeyframe(model_.get(), data_.get(), 0);
    const mjModel* m = model_.get();
    for (int i = 0; i < kParts; ++i) {
      body_[static_cast<std::size_t>(i)] = mj_name2id(m, mjOBJ_BODY, kPartName[i]);
      geom_[static_cast<std::size_t>(i)] = mj_name2id(m, mjOBJ_GEOM, kPartName[i]);
      if (i != kBody) {
        const int j = mj_name2id(m, mjOBJ_JOINT, kPartName[i]);
        qadr_[static_cast<std::size_t>(i)] = m->jnt_qposadr[j];
        dadr_[static_cast<std::size_t>(i)] = m->jnt_dofadr[j];
        eq_[static_cast<std::size_t>(i)] =
            mj_name2id(m, mjOBJ_EQUALITY, (std::string("drive_") + kPartName[i]).c_str());
      }
    }
    roll_adr_ = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "body_roll")];
    // Wing springs: the wings are driven by the springs' torques, not by their constraints.
    if (anchor::HasWingSpring(spec_.anchor)) {
      for (const int i : {kLeftWing, kRightWing})
        m->eq_active[eq_[static_cast<std::size_t>(i)]] = 0;
    }
    for (int i = 1; i < kParts; ++i) {
      m->eq_data[mjNEQDATA * eq_[static_cast<std::size_t>(i)]] =
          data_->qpos[qadr_[static_cast<std::size_t>(i)]];
    }
    // One forward pass: observations of the start, and the drives' stiffness, damping and
    // impedance (constant: their solimp has dmin = dmax) for the feed-forward in Drive.
    mj_forward(m, data_.get());
    for (int r = 0; r < data_->nefc; ++r) {
      if (data_->efc_type[r] != mjCNSTR_EQUALITY) continue;
      for (int i = 1; i < kParts; ++i) {
        if (data_->efc_id[r] == eq_[static_cast<std::size_t>(i)]) {
          const mjtNum* kbip = data_->efc_KBIP + 4 * r;
          drive_k_imp_[static_cast<std::size_t>(i)] = kbip[0] * kbip[2];
          drive_b_[static_cast<std::size_t>(i)] = kbip[1];
        }
      }
    }
    std::memcpy(warnings_.data(), CountWarnings().data(), sizeof(int) * warnings_.size());
    Observe();
  }

  double time_step() const override { return mujoco_.time_step; }

  void Drive(const anchor::AnchorDrive& d) override {
    if (anchor::HasWingSpring(spec_.anchor)) {
      // The spring's torque toward the motor, held over the step (its work is booked in Step).
      for (const int i : {kLeftWing, kRightWing}) {
        const auto u = static_cast<std::size_t>(i);
        spring_torque_[u] = anchor::WingSpringTorque(spec_.anchor, d.angle[u], d.rate[u],
                                                     data_->qpos[qadr_[u]], data_->qvel[dadr_[u]]);
        data_->qfrc_applied[dadr_[u]] = spring_torque_[u];
      }
    }
    // A drive's constraint asks for the acceleration -b v - k imp (q - target). With the target
    // led by the reference's rate and acceleration, target = q_ref + (b v_ref + a_ref) / (k imp),
    // that is a_ref - b (v - v_ref) - k imp (q - q_ref): the joint follows the moving reference
    // instead of lagging it by b v_ref / (k imp) (2 drive time constants of rate).
    for (int i = 1; i < kParts; ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (drive_k_imp_[u] == 0) continue;  // a spring-driven wing: its constraint is off
      model_->eq_data[mjNEQDATA * eq_[u]] =
          d.angle[u] + (drive_b_[u] * d.rate[u] + d.accel[u]) / drive_k_imp_[u];
    }
  }

  void Step() override {
    mjModel* m = model_.get();
    mjData* d = data_.get();
    const int nv = m->nv;
    std::vector<mjtNum> v0(d->qvel, d->qvel + nv);
    try {
      mj_step(m, d);
    } catch (const std::runtime_error& e) {
      obs_.fault = e.what();
      return;
    }
    // Work of the step's constraint forces at the mean of the step's velocities; the forces and
    // their Jacobian are those mj_step solved at the start of the step.
    std::vector<mjtNum> vm(static_cast<std::size_t>(nv)),
        jv(static_cast<std::size_t>(std::max(d->nefc, 1)));
    for (int k = 0; k < nv; ++k)
      vm[static_cast<std::size_t>(k)] = 0.5 * (v0[static_cast<std::size_t>(k)] + d->qvel[k]);
    mj_mulJacVec(m, d, jv.data(), vm.data());
    work_ = {};
    for (int r = 0; r < d->nefc; ++r) {
      const double w = d->efc_force[r] * jv[static_cast<std::size_t>(r)] * mujoco_.time_step;
      if (d->efc_type[r] == mjCNSTR_EQUALITY) {
        for (int i = 1; i < kParts; ++i) {
          if (d->efc_id[r] == eq_[static_cast<std::size_t>(i)])
            work_.joint[static_cast<std::size_t>(i)] += w;
        }
      } else {
        work_.ground += w;
      }
    }
    const ContactNormal n = ContactNormals(d, jv);
    work_.ground_normal = n.power * mujoco_.time_step;
    work_.ground_normal_impulse = n.force * mujoco_.time_step;
    // A wing spring's torque, constant over the step, at the step's mean joint rate (as every
    // other work here: the change of kinetic energy it makes in a semi-implicit Euler step).
    for (int i = 1; i < kParts; ++i) {
      const auto u = static_cast<std::size_t>(i);
      work_.joint[u] +=
          spring_torque_[u] * vm[static_cast<std::size_t>(dadr_[u])] * mujoco_.time_step;
    }
    // mj_step leaves positions and velocities at the step's end but the derived quantities at its
    // start: bring kinematics, inertia, velocities and contacts up to the end for the observation.
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_comVel(m, d);
    mj_collision(m, d);
    Observe();
    const std::array<int, 5> now = CountWarnings();
    static const char* kWarn[5] = {"bad qpos", "bad qvel", "bad qacc", "contact list full",
                                   "constraint list full"};
    for (std::size_t k = 0; k < now.size(); ++k) {
      if (now[k] != warnings_[k]) obs_.fault = std::string("MuJoCo warning: ") + kWarn[k];
    }
  }

  const anchor::AnchorObservation& observation() const override { return obs_; }
  const anchor::AnchorStepWork& last_work() const override { return work_; }

 private:
  std::array<int, 5> CountWarnings() const {
    const mjData* d = data_.get();
    return {d->warning[mjWARN_BADQPOS].number, d->warning[mjWARN_BADQVEL].number,
            d->warning[mjWARN_BADQACC].number, d->warning[mjWARN_CONTACTFULL].number,
            d->warning[mjWARN_CNSTRFULL].number};
  }

  void Observe() {
    const mjModel* m = model_.get();
    const mjData* d = data_.get();
    double mass = 0;
    anchor::PlanarVector com, com_v;
    double potential = 0;
    for (int i = 0; i < kParts; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const int b = body_[u], g = geom_[u];
      const double mb = m->body_mass[b];
      const mjtNum* p = d->xipos + 3 * b;
      mjtNum v6[6];
      mj_objectVelocity(m, d, mjOBJ_BODY, b, v6, 0);  // at the body's centre of mass, world frame
      obs_.contact_centre[u] = {d->geom_xpos[3 * g], d->geom_xpos[3 * g + 2]};
      obs_.velocity[u] = {v6[3], v6[5]};
      obs_.touching[u] = false;
      if (i != kBody) obs_.joint_angle[u] = d->qpos[qadr_[u]];
      mass += mb;
      com.x += mb * p[0];
      com.z += mb * p[2];
      com_v.x += mb * v6[3];
      com_v.z += mb * v6[5];
      potential -= mb * (m->opt.gravity[0] * p[0] + m->opt.gravity[2] * p[2]);
    }
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      if (con.dist > kTouchDistance) continue;
      for (int i = 0; i < kParts; ++i) {
        if (con.geom1 == geom_[static_cast<std::size_t>(i)] ||
            con.geom2 == geom_[static_cast<std::size_t>(i)]) {
          obs_.touching[static_cast<std::size_t>(i)] = true;
        }
      }
    }
    obs_.body = {d->xipos[3 * body_[kBody]], d->xipos[3 * body_[kBody] + 2]};
    obs_.com = {com.x / mass, com.z / mass};
    obs_.com_velocity = {com_v.x / mass, com_v.z / mass};
    obs_.body_roll = d->qpos[roll_adr_];
    // Kinetic energy 1/2 v' M v with the mass matrix of the current configuration.
    std::vector<mjtNum> mv(static_cast<std::size_t>(m->nv));
    mj_mulM(m, d, mv.data(), d->qvel);
    double kinetic = 0;
    for (int k = 0; k < m->nv; ++k) kinetic += 0.5 * d->qvel[k] * mv[static_cast<std::size_t>(k)];
    obs_.kinetic = kinetic;
    obs_.potential = potential;
    obs_.out_of_plane = 0;  // generalized coordinates: the motion is planar by construction
  }

  anchor::AnchorTrialSpec spec_;
  mujoco_anchor::MujocoSettings mujoco_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  std::array<int, kParts> body_{}, geom_{}, qadr_{}, dadr_{}, eq_{};
  std::array<double, kParts> drive_k_imp_{}, drive_b_{};
  std::array<double, kParts> spring_torque_{};  ///< N m, each wing spring's over this step
  int roll_adr_ = 0;
  std::array<int, 5> warnings_{};
  anchor::AnchorObservation obs_;
  anchor::AnchorStepWork work_;
};

}  // namespace

std::string ModelXml(const anchor::AnchorTrialSpec& spec, const mujoco_anchor::MujocoSettings& mj,
                     const anchor::AnchorPose& pose, anchor::PlanarVector gravity) {
  const model::RobotParams& r = spec.robot;
  const anchor::AnchorSettings& a = spec.anchor;
  const double R = r.wing_length, L = r.leg_length, tip = a.tip_radius, mw = a.wing_mass;
  const anchor::AnchorLeg leg = anchor::AnchorLegOf(r, a);
  const double i_body = anchor::AnchorBodyInertia(r, a), i_leg = leg.inertia,
               i_wing = mw * R * R / 12.0;
  std::ostringstream x;
  x << "<!-- selfright: the \"2-D\" robot of Xuan & Li (Sec. V.C) for MuJoCo " << MujocoVersion()
    << ", made from the experiment's config (docs/anchor.md).\n"
    << "     Units SI, angles in radians. x right, z up; every hinge turns about +y (clockwise as "
       "drawn), the\n"
    << "     left wing's about -y so that both wing joints read the wing angle theta_W. The "
       "keyframe is the\n"
    << "     trial's start; the equality constraints drive the joints (selfright moves their "
       "targets each step). -->\n";
  x << "<mujoco model=\"selfright_robot\">\n";
  x << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  x << "  <option timestep=\"" << F(mj.time_step) << "\" integrator=\""
    << IntegratorXml(mj.integrator) << "\" cone=\"" << ConeXml(mj.cone) << "\" solver=\""
    << SolverXml(mj.solver) << "\" tolerance=\"" << F(mj.tolerance) << "\" iterations=\""
    << mj.iterations << "\" impratio=\"" << F(mj.impratio) << "\" noslip_iterations=\""
    << mj.noslip_iterations << "\" gravity=\"" << F(gravity.x) << " 0 " << F(gravity.z) << "\"/>\n";
  x << "  <size njmax=\"64\" nconmax=\"16\"/>\n";
  x << "  <default>\n";
  x << "    <geom type=\"sphere\" size=\"" << F(tip)
    << "\" contype=\"0\" conaffinity=\"1\" condim=\"3\" margin=\"" << F(kListDistance)
    << "\" gap=\"" << F(kListDistance) << "\" friction=\"" << F(r.friction) << " 0 0\" solref=\""
    << F(mj.contact_time_constant) << " " << F(mj.contact_damping_ratio) << "\" solimp=\""
    << F(mj.contact_impedance_min) << " " << F(mj.contact_impedance_max) << " "
    << F(mj.contact_impedance_width) << " 0.5 2\"/>\n";
  x << "    <equality solref=\"" << F(mj.drive_time_constant) << " 1\" solimp=\""
    << F(mj.drive_impedance) << " " << F(mj.drive_impedance) << " 0.001 0.5 2\"/>\n";
  x << "  </default>\n";
  x << "  <worldbody>\n";
  x << "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"1\" "
       "conaffinity=\"0\"/>\n";
  x << "    <body name=\"body\" pos=\"0 0 " << F(tip) << "\">\n";
  x << "      <joint name=\"body_x\" type=\"slide\" axis=\"1 0 0\"/>\n";
  x << "      <joint name=\"body_z\" type=\"slide\" axis=\"0 0 1\"/>\n";
  x << "      <joint name=\"body_roll\" type=\"hinge\" axis=\"0 1 0\"/>\n";
  x << "      <inertial pos=\"0 0 0\" mass=\"" << F(r.body_mass) << "\" diaginertia=\"" << F(i_body)
    << " " << F(i_body) << " " << F(i_body) << "\"/>\n";
  x << "      <geom name=\"body\"/>\n";
  for (const auto& [name, sign, axis] :
       {std::tuple<const char*, double, const char*>{"wing_left", -1.0, "0 -1 0"},
        {"wing_right", 1.0, "0 1 0"}}) {
    x << "      <body name=\"" << name << "\">\n";
    x << "        <joint name=\"" << name << "\" type=\"hinge\" axis=\"" << axis << "\"/>\n";
    x << "        <inertial pos=\"" << F(sign * 0.5 * R) << " 0 0\" mass=\"" << F(mw)
      << "\" diaginertia=\"" << F(i_wing) << " " << F(i_wing) << " " << F(i_wing) << "\"/>\n";
    x << "        <geom name=\"" << name << "\" pos=\"" << F(sign * R) << " 0 0\"/>\n";
    x << "      </body>\n";
  }
  x << "      <body name=\"leg\">\n";
  x << "        <joint name=\"leg\" type=\"hinge\" axis=\"0 1 0\"/>\n";
  x << "        <inertial pos=\"0 0 " << F(leg.com) << "\" mass=\"" << F(leg.mass)
    << "\" diaginertia=\"" << F(i_leg) << " " << F(i_leg) << " " << F(i_leg) << "\"/>\n";
  x << "        <geom name=\"leg\" pos=\"0 0 " << F(L) << "\"/>\n";
  x << "      </body>\n";
  x << "    </body>\n";
  x << "  </worldbody>\n";
  x << "  <equality>\n";
  for (const char* j : {"wing_left", "wing_right", "leg"}) {
    x << "    <joint name=\"drive_" << j << "\" joint1=\"" << j << "\" polycoef=\"0 0 0 0 0\"/>\n";
  }
  x << "  </equality>\n";
  const double z0 = R * std::sin(pose.wing_angle) + pose.lift;
  x << "  <keyframe>\n";
  x << "    <key name=\"start\" qpos=\"0 " << F(z0) << " 0 " << F(pose.wing_angle) << " "
    << F(pose.wing_angle) << " " << F(pose.leg_angle) << "\"/>\n";
  x << "  </keyframe>\n";
  x << "</mujoco>\n";
  return x.str();
}

anchor::AnchorEngineFactory MujocoFactory(const anchor::AnchorTrialSpec& spec,
                                          const mujoco_anchor::MujocoSettings& mujoco) {
  return [spec, mujoco](const anchor::AnchorPose& pose,
                        anchor::PlanarVector gravity) -> std::unique_ptr<anchor::AnchorEngine> {
    return std::make_unique<MujocoEngine>(spec, mujoco, pose, gravity);
  };
}

model::TrialResult RunMujocoTrial(const experiment::ExperimentSpec& e,
                                  const model::TrialPoint& point,
                                  std::vector<model::TrajectorySample>* trajectory,
                                  double sample_interval) {
  const anchor::AnchorTrialSpec spec = anchor::MakeAnchorTrialSpec(e, point);
  try {
    return anchor::RunAnchorTrial(spec, model::EngineName(model::Engine::kMujoco),
                                  MujocoFactory(spec, e.mujoco), trajectory, sample_interval);
  } catch (const std::runtime_error& err) {
    model::TrialResult r;
    r.engine = model::EngineName(model::Engine::kMujoco);
    r.outcome = model::Outcome::kNumericalFault;
    r.reason = err.what();
    return r;
  }
}

std::string MujocoVersion() { return mj_versionString(); }

}  // namespace selfright::mujoco_anchor
