#include "host/sim/robot_model.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <tinyxml2.h>

#include "host/common/input_error.h"
#include "host/config/muscle_names.h"

namespace ep {
namespace {

// A moment arm below this is "does not span the joint"; above the sign must match.
constexpr double kMinimumMomentArmM = 1e-3;
constexpr double kNotSpannedMomentArmM = 1e-9;
constexpr int kTendonUserValues = 4;  // row, sign_hip, sign_knee, sign_ankle

std::string joint_name(int leg, int joint_in_leg) {
  return std::string(robot::kLegJointNames[joint_in_leg]) + std::string(robot::kLegSuffixes[leg]);
}

std::string describe(double value) {
  std::ostringstream stream;
  stream.precision(4);
  stream << value;
  return stream.str();
}

// A number as MJCF text that reads back to the same double.
std::string describe_exactly(double value) {
  std::ostringstream stream;
  stream.precision(17);
  stream << value;
  return stream.str();
}

class Binder {
 public:
  Binder(const mjModel& model, const std::filesystem::path& path) : model_(model), path_(path) {}

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError("model '" + path_.string() + "': " + message);
  }

  int require(mjtObj type, const std::string& name, const char* kind) const {
    const int id = mj_name2id(&model_, type, name.c_str());
    if (id < 0) fail("has no " + std::string(kind) + " '" + name + "'");
    return id;
  }

  int require_hinge(const std::string& name) const {
    const int id = require(mjOBJ_JOINT, name, "joint");
    if (model_.jnt_type[id] != mjJNT_HINGE) fail("joint '" + name + "' must be a hinge");
    return id;
  }

 private:
  const mjModel& model_;
  const std::filesystem::path& path_;
};

void require_model_file(const std::filesystem::path& path) {
  std::error_code error_code;
  if (!std::filesystem::is_regular_file(path, error_code)) {
    throw InputError("model '" + path.string() + "' does not exist or is not a file");
  }
}

ModelHandle load_mjcf(const std::filesystem::path& path) {
  char error[1024] = "";
  ModelHandle model(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  if (!model) throw InputError("cannot load model '" + path.string() + "': " + error);
  return model;
}

// Whether `m`'s tendons are geometry only: no force of their own, and nothing acts, senses or
// constrains through them.
bool tendons_carry_no_force(const mjModel& m) {
  for (int tendon = 0; tendon < m.ntendon; ++tendon) {
    if (m.tendon_stiffness[tendon] != 0.0 || m.tendon_damping[tendon] != 0.0 ||
        m.tendon_frictionloss[tendon] != 0.0 || m.tendon_limited[tendon]) {
      return false;
    }
  }
  for (int actuator = 0; actuator < m.nu; ++actuator) {
    if (m.actuator_trntype[actuator] == mjTRN_TENDON) return false;
  }
  for (int sensor = 0; sensor < m.nsensor; ++sensor) {
    if (m.sensor_objtype[sensor] == mjOBJ_TENDON) return false;
  }
  for (int equality = 0; equality < m.neq; ++equality) {
    if (m.eq_type[equality] == mjEQ_TENDON) return false;
  }
  return true;
}

// An MJCF document compiled from memory under `name`; null when it does not compile, with
// MuJoCo's message in `error`.
ModelHandle compile_document(const tinyxml2::XMLDocument& document, const std::string& name,
                             std::string& error) {
  tinyxml2::XMLPrinter printer;
  document.Print(&printer);
  // mjVFS holds 2000 file names of 1000 characters: too large for the stack.
  auto files = std::make_unique<mjVFS>();
  mj_defaultVFS(files.get());
  const int size = printer.CStrSize() - 1;  // without the terminating zero
  if (mj_makeEmptyFileVFS(files.get(), name.c_str(), size) != 0) {
    error = "cannot hold the model in memory";
    return nullptr;
  }
  std::memcpy(files->filedata[mj_findFileVFS(files.get(), name.c_str())], printer.CStr(),
              std::size_t(size));
  char message[1024] = "";
  ModelHandle model(mj_loadXML(name.c_str(), files.get(), message, sizeof message));
  mj_deleteVFS(files.get());
  error = message;
  return model;
}

// The MJCF at `path` as a document; null when it does not parse or includes other files
// (their contents would be lost when it is compiled from memory).
std::unique_ptr<tinyxml2::XMLDocument> self_contained_document(const std::filesystem::path& path) {
  auto document = std::make_unique<tinyxml2::XMLDocument>();
  if (document->LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) return nullptr;
  const tinyxml2::XMLElement* root = document->RootElement();
  if (!root || root->FirstChildElement("include")) return nullptr;
  return document;
}

// The body element named `name` anywhere below `element`; null when there is none.
tinyxml2::XMLElement* find_body(tinyxml2::XMLElement* element, const char* name) {
  for (tinyxml2::XMLElement* child = element->FirstChildElement(); child;
       child = child->NextSiblingElement()) {
    if (std::strcmp(child->Name(), "body") == 0 && child->Attribute("name", name)) return child;
    if (tinyxml2::XMLElement* found = find_body(child, name)) return found;
  }
  return nullptr;
}

// The document on the stand: the torso's free joint removed (a body without a joint is welded
// to its parent, the world) and the torso raised by kStandLiftM. Throws InputError naming what
// is missing.
void mount_on_stand(tinyxml2::XMLDocument& document, const std::filesystem::path& path) {
  tinyxml2::XMLElement* world = document.RootElement()->FirstChildElement("worldbody");
  tinyxml2::XMLElement* torso = world ? find_body(world, "torso") : nullptr;
  tinyxml2::XMLElement* root = torso ? torso->FirstChildElement("freejoint") : nullptr;
  if (!root) {
    throw InputError("model '" + path.string() +
                     "': the stand needs body 'torso' with a <freejoint> in its MJCF");
  }
  torso->DeleteChild(root);
  double x = 0, y = 0, z = 0;
  if (const char* position = torso->Attribute("pos")) {
    if (std::sscanf(position, "%lf %lf %lf", &x, &y, &z) != 3) {
      throw InputError("model '" + path.string() + "': body 'torso' has pos \"" +
                       std::string(position) + "\", not three numbers");
    }
  }
  const std::string raised = describe_exactly(x) + " " + describe_exactly(y) + " " +
                             describe_exactly(z + kStandLiftM);
  torso->SetAttribute("pos", raised.c_str());
}

// The model episodes step (RobotModel::physics_model): `full` compiled again from `document`
// (the MJCF it was compiled from; null when it could not be read so) without its top-level
// <tendon> sections, when they carry no force and the rest compiles identically; else a copy
// of `full`. Takes the tendons out of `document`.
ModelHandle physics_model_of(tinyxml2::XMLDocument* document, const std::string& name,
                             const mjModel& full) {
  if (document && full.ntendon > 0 && tendons_carry_no_force(full)) {
    tinyxml2::XMLElement* root = document->RootElement();
    while (tinyxml2::XMLElement* tendons = root->FirstChildElement("tendon")) {
      root->DeleteChild(tendons);
    }
    std::string error;
    ModelHandle stripped = compile_document(*document, name, error);
    if (stripped && stripped->ntendon == 0 && stripped->nq == full.nq && stripped->nv == full.nv &&
        stripped->nbody == full.nbody && stripped->njnt == full.njnt &&
        stripped->ngeom == full.ngeom && stripped->nsite == full.nsite && stripped->nu == full.nu &&
        stripped->nsensor == full.nsensor) {
      stripped->opt = full.opt;
      return stripped;
    }
  }
  return ModelHandle(mj_copyModel(nullptr, &full));
}

// The torso's free joint: the address of its qpos (x y z, then the quaternion).
int bind_root(const mjModel& m, const Binder& binder, int torso_body) {
  const int root_joint = m.body_jntadr[torso_body];
  if (root_joint < 0 || m.jnt_type[root_joint] != mjJNT_FREE) {
    binder.fail("body 'torso' must have a free joint as its first joint");
  }
  return m.jnt_qposadr[root_joint];
}

// The six leg hinges in actuated order, each with its range; the two wheel hinges exist.
std::array<JointBinding, robot::kActuatedJointCount> bind_joints(const mjModel& m,
                                                                 const Binder& binder) {
  std::array<JointBinding, robot::kActuatedJointCount> joints{};
  for (int leg = 0; leg < robot::kLegCount; ++leg) {
    for (int joint = 0; joint < robot::kJointsPerLeg; ++joint) {
      const std::string name = joint_name(leg, joint);
      const int id = binder.require_hinge(name);
      if (!m.jnt_limited[id]) binder.fail("joint '" + name + "' has no range (limits)");
      joints[std::size_t(robot::actuated_joint_index(leg, joint))] = {
          m.jnt_qposadr[id], m.jnt_dofadr[id], m.jnt_range[2 * id], m.jnt_range[2 * id + 1]};
    }
  }
  for (const char* wheel : {"wheel_l", "wheel_r"}) binder.require_hinge(wheel);
  return joints;
}

// A muscle's tendon: a spatial tendon through sites only, from NAME_origin to NAME_insertion.
int bind_muscle_route(const mjModel& m, const Binder& binder, const std::string& name) {
  const int tendon = binder.require(mjOBJ_TENDON, name, "muscle tendon");
  const int first = m.tendon_adr[tendon];
  const int count = m.tendon_num[tendon];
  for (int wrap = first; wrap < first + count; ++wrap) {
    if (m.wrap_type[wrap] != mjWRAP_SITE) {
      binder.fail("muscle tendon '" + name + "' must be a spatial tendon through sites only");
    }
  }
  const std::string origin = name + "_origin";
  const std::string insertion = name + "_insertion";
  binder.require(mjOBJ_SITE, origin, "site");
  binder.require(mjOBJ_SITE, insertion, "site");
  if (count < 2 || m.wrap_objid[first] != mj_name2id(&m, mjOBJ_SITE, origin.c_str()) ||
      m.wrap_objid[first + count - 1] != mj_name2id(&m, mjOBJ_SITE, insertion.c_str())) {
    binder.fail("muscle tendon '" + name + "' must run from site '" + origin + "' to site '" +
                insertion + "'");
  }
  return tendon;
}

// The tendon's user values (its row of R and the signs of that row) against the topology of
// docs/design.md 5.2, and its moment arms at the zero posture (`data` after mj_fwdPosition)
// against those signs: at least 1 mm where it spans a joint, none where it does not.
void check_muscle_topology(const mjModel& m, const mjData& data, const Binder& binder,
                           const std::array<JointBinding, robot::kActuatedJointCount>& joints,
                           int leg, int muscle, int tendon) {
  const std::string name = muscle_name(std::size_t(leg), std::size_t(muscle));
  const mjtNum* user = m.tendon_user + tendon * m.nuser_tendon;
  if (int(user[0]) != muscle || user[0] != std::floor(user[0])) {
    binder.fail("muscle tendon '" + name + "' says it is row " + describe(user[0]) +
                " of R; the topology has it as row " + std::to_string(muscle));
  }
  for (int joint = 0; joint < robot::kJointsPerLeg; ++joint) {
    const int expected = body::moment_arm_sign(muscle, joint);
    if (user[1 + joint] != expected) {
      binder.fail("muscle tendon '" + name + "' gives sign " + describe(user[1 + joint]) +
                  " for " + joint_name(leg, joint) + "; the topology (docs/design.md 5.2) has " +
                  std::to_string(expected));
    }
    const int dof = joints[std::size_t(robot::actuated_joint_index(leg, joint))].dof_address;
    const double moment_arm = data.ten_J[tendon * m.nv + dof];
    const bool spans = expected != 0;
    if (spans && !(moment_arm * expected >= kMinimumMomentArmM)) {
      binder.fail("muscle tendon '" + name + "' has moment arm " + describe(moment_arm) +
                  " m about " + joint_name(leg, joint) + " at the zero posture; its sign " +
                  "must be " + std::to_string(expected) + " and its size at least 1 mm");
    }
    if (!spans && std::abs(moment_arm) > kNotSpannedMomentArmM) {
      binder.fail("muscle tendon '" + name + "' changes length with " + joint_name(leg, joint) +
                  ", which it does not span");
    }
  }
}

}  // namespace

RobotModel RobotModel::load(const std::filesystem::path& path, const RunConfig& config,
                            Mount mount) {
  install_mujoco_message_handlers();
  require_model_file(path);
  std::unique_ptr<tinyxml2::XMLDocument> document = self_contained_document(path);
  const std::string name = path.filename().string();
  ModelHandle model;
  if (mount == Mount::stand) {
    if (!document) {
      throw InputError("model '" + path.string() +
                       "': the stand needs an MJCF that parses and includes no other files");
    }
    mount_on_stand(*document, path);
    std::string error;
    model = compile_document(*document, name, error);
    if (!model) throw InputError("cannot load model '" + path.string() + "' on the stand: " + error);
  } else {
    model = load_mjcf(path);
  }
  model->opt.timestep = config.episode.physics_step_s;
  // On the stand nothing touches anything (the feet hang above the floor, the robot's parts do
  // not collide): no contact to detect at each step.
  if (mount == Mount::stand) model->opt.disableflags |= mjDSBL_CONTACT;
  const mjModel& m = *model;
  const Binder binder(m, path);
  RobotModel robot;
  robot.path_ = path;
  robot.mount_ = mount;
  robot.torso_body_ = binder.require(mjOBJ_BODY, "torso", "body");
  robot.root_qpos_address_ =
      mount == Mount::stand ? -1 : bind_root(m, binder, robot.torso_body_);
  robot.joints_ = bind_joints(m, binder);
  if (m.nuser_tendon < kTendonUserValues) {
    binder.fail("tendons carry " + std::to_string(m.nuser_tendon) +
                " user values; the muscle topology needs " + std::to_string(kTendonUserValues) +
                " (<size nuser_tendon=\"4\"/>: row sign_hip sign_knee sign_ankle)");
  }

  // Geometry at the zero posture: tendon lengths l(0) and their Jacobian (the moment arms).
  DataHandle data(mj_makeData(&m));
  mj_fwdPosition(&m, data.get());
  for (int leg = 0; leg < robot::kLegCount; ++leg) {
    for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
      const int tendon = bind_muscle_route(m, binder, muscle_name(std::size_t(leg), std::size_t(muscle)));
      check_muscle_topology(m, *data, binder, robot.joints_, leg, muscle, tendon);
      robot.muscle_tendons_[leg][muscle] = tendon;
      robot.route_length_m_[leg][muscle] = data->ten_length[tendon];
    }
  }
  robot.physics_model_ = physics_model_of(document.get(), name, m);
  robot.model_ = std::move(model);
  return robot;
}

void check_initial_angle_ranges(const RobotModel& robot, const EpisodeConfig& episode) {
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    const JointBinding& binding = robot.joints()[joint];
    if (episode.initial_angle_min_rad[joint] < binding.range_min_rad ||
        episode.initial_angle_max_rad[joint] > binding.range_max_rad) {
      throw InputError("initial angle range [" + describe(episode.initial_angle_min_rad[joint]) +
                       ", " + describe(episode.initial_angle_max_rad[joint]) + "] rad of " +
                       std::string(robot::kActuatedJointNames[joint]) +
                       " leaves its joint range [" + describe(binding.range_min_rad) + ", " +
                       describe(binding.range_max_rad) + "] in model '" + robot.path().string() +
                       "'");
    }
  }
}

}  // namespace ep
