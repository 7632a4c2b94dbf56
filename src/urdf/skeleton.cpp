// dmc-model init: a side-file skeleton from a URDF (docs/robot-description.md, "Bringing up a new robot").
// Everything it proposes is a guess from names and the tree; every motor value is the placeholder FILL_IN,
// which the loader refuses until a person has replaced it.
#include <dmc/urdf.hpp>

#include <urdf_parser/urdf_parser.h>

#include "../config/yaml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace dmc::urdf {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The name split at every character that is not a letter or a digit ("hand_ft_link" -> hand, ft, link),
/// lower case.
std::vector<std::string> tokens(const std::string& name) {
  std::vector<std::string> t(1);
  for (char c : lower(name)) {
    if (std::isalnum(static_cast<unsigned char>(c))) t.back() += c;
    else if (!t.back().empty()) t.emplace_back();
  }
  if (t.back().empty()) t.pop_back();
  return t;
}

bool hasToken(const std::string& name, const std::string& tok) {
  const auto t = tokens(name);
  return std::find(t.begin(), t.end(), tok) != t.end();
}
bool contains(const std::string& name, const std::string& part) { return lower(name).find(part) != std::string::npos; }

/// 'r', 'l' or 0 from a name: a token right/left/r/l, or a first token like RLEG / LARM.
char sideOf(const std::string& name) {
  for (const auto& t : tokens(name)) {
    if (t == "right" || t == "r") return 'r';
    if (t == "left" || t == "l") return 'l';
  }
  const auto t = tokens(name);
  if (!t.empty() && t[0].size() > 1 && (t[0][0] == 'r' || t[0][0] == 'l')) {
    const std::string rest = t[0].substr(1);
    if (rest.rfind("leg", 0) == 0 || rest.rfind("arm", 0) == 0) return t[0][0];
  }
  return 0;
}

enum class Chain { None, Leg, Arm };

Chain chainOf(const std::string& joint) {
  for (const char* x : {"gripper", "finger", "thumb", "hand"})
    if (contains(joint, x)) return Chain::None;
  if (hasToken(joint, "f")) return Chain::None;  // a lone token f: a finger joint in JAXON's naming
  for (const char* x : {"leg", "hip", "knee", "ankle", "foot"})
    if (contains(joint, x)) return Chain::Leg;
  for (const char* x : {"arm", "shoulder", "elbow", "wrist"})
    if (contains(joint, x)) return Chain::Arm;
  return Chain::None;
}

/// Sensors that <gazebo reference="R"><sensor type="T"> declares: (R, T, sensor name).
struct GazeboSensor {
  std::string reference, type, name;
};

std::string attribute(const std::string& tag, const std::string& name) {
  const std::size_t p = tag.find(name + "=\"");
  if (p == std::string::npos) return {};
  const std::size_t b = p + name.size() + 2, e = tag.find('"', b);
  return e == std::string::npos ? std::string() : tag.substr(b, e - b);
}

std::vector<GazeboSensor> gazeboSensors(const std::string& xml) {
  std::vector<GazeboSensor> out;
  for (std::size_t g = xml.find("<gazebo"); g != std::string::npos; g = xml.find("<gazebo", g + 1)) {
    const std::size_t close = xml.find("</gazebo>", g);
    const std::string block = xml.substr(g, close == std::string::npos ? std::string::npos : close - g);
    const std::string ref = attribute(block.substr(0, block.find('>')), "reference");
    for (std::size_t s = block.find("<sensor"); s != std::string::npos; s = block.find("<sensor", s + 1)) {
      const std::string tag = block.substr(s, block.find('>', s) - s);
      if (!ref.empty()) out.push_back({ref, attribute(tag, "type"), attribute(tag, "name")});
    }
  }
  return out;
}

/// The name without a last token link or frame (a sensor is named after its link).
std::string stripLinkSuffix(const std::string& n) {
  const std::size_t u = n.rfind('_');
  if (u == std::string::npos || u == 0) return n;
  const std::string last = lower(n.substr(u + 1));
  return last == "link" || last == "frame" ? n.substr(0, u) : n;
}

/// What init proposes, by name: force sensors and IMUs (name -> link).
struct Proposal {
  std::vector<std::pair<std::string, std::string>> forceSensors, imus;
};

/// F/T frames from force_torque sensors and link names (a token ft, or force / sensor in the name); IMUs
/// from imu sensors (named as the sensor) and link names with imu. One F/T per body, one IMU per link.
Proposal proposeSensors(const Model& m, const ::urdf::ModelInterface& u, const std::string& xml) {
  Proposal p;
  std::vector<Index> ftBodies;
  auto addFt = [&](const std::string& link) {
    const Index f = m.find(Model::NameKind::Frame, link);
    if (f == kInvalidIndex || std::count(ftBodies.begin(), ftBodies.end(), m.frames[f].body)) return;
    ftBodies.push_back(m.frames[f].body);
    p.forceSensors.push_back({stripLinkSuffix(link), link});
  };
  auto addImu = [&](const std::string& name, const std::string& link) {
    for (const auto& i : p.imus) if (i.second == link) return;
    p.imus.push_back({name, link});
  };
  for (const auto& s : gazeboSensors(xml)) {
    std::string link = s.reference;
    if (const auto j = u.getJoint(s.reference)) link = j->child_link_name;  // F/T sensors often name a joint
    if (s.type == "force_torque") addFt(link);
    if (s.type == "imu") addImu(s.name.empty() ? stripLinkSuffix(link) : s.name, link);
  }
  for (const auto& f : m.frames) {
    if (f.type != FrameType::Link || contains(f.name, "imu")) continue;
    if (hasToken(f.name, "ft") || contains(f.name, "force") || contains(f.name, "sensor")) addFt(f.name);
  }
  for (const auto& f : m.frames)
    if (f.type == FrameType::Link && contains(f.name, "imu")) addImu(stripLinkSuffix(f.name), f.name);
  return p;
}

/// Per side and chain, the bodies of the chain in depth order (root side first).
std::map<std::pair<char, Chain>, std::vector<Index>> chains(const Model& m) {
  std::map<std::pair<char, Chain>, std::vector<Index>> c;
  for (Index b = 1; b < m.nbodies; ++b) {
    const Chain k = chainOf(m.jointNames[b]);
    const char side = sideOf(m.jointNames[b]);
    if (k != Chain::None && side != 0) c[{side, k}].push_back(b);  // body order is depth-first: parents first
  }
  return c;
}

/// The link frame of body b whose name has `want` (else the body's own link).
std::string linkOnBody(const Model& m, Index b, const std::vector<std::string>& want) {
  for (const auto& w : want)
    for (const auto& f : m.frames)
      if (f.type == FrameType::Link && f.body == b && contains(f.name, w)) return f.name;
  return m.bodyNames[b];
}

std::string sensorOnBody(const Model& m, const Proposal& p, Index b) {
  for (const auto& fs : p.forceSensors)
    if (m.frames[m.frameId(fs.second)].body == b) return fs.first;
  return {};
}

void writeHeader(std::ostringstream& y, const Model& m, const LoadReport& report, const std::string& rel) {
  y << "# Side file skeleton written by `dmc-model init` (docs/robot-description.md, \"Bringing up a new robot\").\n"
       "# Replace every " << kFillIn << " (the loader refuses the file until none is left) and check every\n"
       "# proposal: sensors and contacts are guessed from link names and <sensor> elements, at link origins.\n";
  if (!report.warnings.empty()) y << "# The URDF loads with these warnings (`dmc-model check`):\n";
  for (const auto& w : report.warnings) y << "#   [" << w.code << "] " << w.element << "\n";
  y << "format: 1\nurdf: " << rel << "\nroot_link: " << m.bodyNames[0] << "\n";
  std::set<std::string> packages;  // of the package:// meshes that do not resolve
  for (const auto& f : report.meshes)
    if (f.path.empty() && f.uri.rfind("package://", 0) == 0) packages.insert(f.uri.substr(10, f.uri.find('/', 10) - 10));
  if (!packages.empty()) y << "# packages:                # for the meshes (a viewer needs them): NAME: folder relative to this file\n";
  for (const auto& p : packages) y << "#   " << p << ": path/to/" << p << "\n";
  y << "motors:                     # one entry per motor type (SI units)\n  motor_a:\n";
  for (const char* k : {"torque_constant", "rotor_inertia", "resistance", "inductance", "bus_voltage"})
    y << "    " << k << ": " << kFillIn << "\n";
  y << "joints:                     # every moving joint: its motor type and gear ratio\n";
  for (Index b = 1; b < m.nbodies; ++b)
    y << "  " << m.jointNames[b] << ": {motor: " << kFillIn << ", gear_ratio: " << kFillIn << "}\n";
}

void writeContacts(std::ostringstream& y, const Model& m, const Proposal& p) {
  const auto ch = chains(m);
  y << "contacts:                   # origins at link origins: move each to the surface; sizes are guesses"
    << (ch.empty() ? "\n  {}\n" : "\n");
  for (const auto& [key, bodies] : ch) {
    const std::string side(1, key.first);
    const Index last = bodies.back();
    std::string sensor = sensorOnBody(m, p, last);
    const std::string sensed = sensor.empty() ? "" : ", sensor: " + sensor;
    if (key.second == Chain::Leg) {
      y << "  " << side << "leg_sole: {link: " << linkOnBody(m, last, {"sole", "foot"})
        << ", xyz: [0, 0, 0], rpy: [0, 0, 0], size: [0.2, 0.1]" << sensed << "}\n";
      if (bodies.size() >= 4)  // hip yaw, roll, pitch, then the knee: the third body is the thigh
        y << "  " << side << "leg_thigh_back: {link: " << m.bodyNames[bodies[2]]
          << ", xyz: [0, 0, 0], rpy: [0, 1.5707963267948966, 0], size: [0.2, 0.1]}  # z = +x of the thigh link\n";
    } else {
      y << "  " << side << "arm_palm: {link: " << linkOnBody(m, last, {"palm", "hand", "tool"})
        << ", xyz: [0, 0, 0], rpy: [0, 0, 0], size: [0.08, 0.08]" << sensed << "}\n";
    }
  }
  y << "contact_geometry: []        # simulator contact spheres: {link, radius, xyz} per sphere\n";
}

/// The IMUs: only those on the root body are proposed (the online system estimates the root attitude from
/// the first IMU as if it sat on the root, and refuses any other); one on another link is written as a
/// comment and reported in `warnings`. Without a root IMU, one at the root link's origin.
void writeImus(std::ostringstream& y, const Model& m, const Proposal& p, std::vector<std::string>* warnings) {
  y << "imus:\n";
  bool onRoot = false;
  for (const auto& [n, link] : p.imus) {
    const std::string entry = n + ": {link: " + link + ", xyz: [0, 0, 0], rpy: [0, 0, 0]}";
    const Index f = m.find(Model::NameKind::Frame, link);
    if (f != kInvalidIndex && m.frames[f].body == 0) {
      y << "  " << entry << "\n";
      onRoot = true;
      continue;
    }
    const std::string why = "IMU '" + n + "' on link '" + link + "' is not on the root link '" + m.bodyNames[0] +
                            "': not proposed (the online system needs the IMU on the root link)";
    y << "  # " << entry << "  # " << why << "\n";
    if (warnings) warnings->push_back(why);
  }
  if (!onRoot)  // none on the root: the root link, where humanoids carry it (check)
    y << "  imu: {link: " << m.bodyNames[0] << ", xyz: [0, 0, 0], rpy: [0, 0, 0]}  # no IMU named on the root in the URDF: in the root\n";
}

}  // namespace

std::string sideFileSkeleton(const std::string& urdfPath, const std::string& urdfRelative,
                             std::vector<std::string>* warnings) {
  LoadReport report;
  LoadOptions options;
  options.report = &report;
  const Model m = loadUrdf(urdfPath, options);
  const std::string xml = parsableUrdfText(config::readTextFile(urdfPath), "robot");
  const ::urdf::ModelInterfaceSharedPtr u = ::urdf::parseURDF(xml);
  if (!u) throw DescriptionError(urdfPath + ": not a valid URDF");
  const Proposal p = proposeSensors(m, *u, xml);
  std::ostringstream y;
  writeHeader(y, m, report, urdfRelative);
  y << "force_sensors:              # proposed from link names / <sensor> elements\n";
  for (const auto& [n, link] : p.forceSensors) y << "  " << n << ": {link: " << link << ", xyz: [0, 0, 0], rpy: [0, 0, 0]}\n";
  if (p.forceSensors.empty()) y << "  {}\n";
  writeImus(y, m, p, warnings);
  writeContacts(y, m, p);
  return y.str();
}

}  // namespace dmc::urdf
