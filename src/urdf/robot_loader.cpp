// URDF + side-file loader. Every error names the file and the element or key; tolerated defects are
// warnings (LoadReport), errors under LoadOptions::strict.
#include <dmc/model_builder.hpp>
#include <dmc/urdf.hpp>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include "../config/yaml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>

namespace dmc::urdf {
namespace {

namespace fs = std::filesystem;
using config::Yaml;

// urdfdom reports parse errors through console_bridge; collect them so the exception can carry them.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_ = true;
  }
  const std::string& text() const { return text_; }
  /// urdfdom logged an error (e.g. an <inertial> it could not parse and then dropped) even if it returned a model.
  bool errors() const { return errors_; }

 private:
  std::string text_;
  bool errors_ = false;
};

std::mutex& consoleMutex() {
  static std::mutex m;
  return m;
}

/// Names of the <tag name="..."> elements in the order the text declares them (a plain scan: names that
/// urdfdom did not parse, e.g. inside comments, are looked up and dropped by the caller).
std::vector<std::string> declarationOrder(const std::string& xml, const std::string& tag) {
  std::vector<std::string> names;
  const std::string open = "<" + tag;
  for (std::size_t pos = xml.find(open); pos != std::string::npos; pos = xml.find(open, pos + 1)) {
    const char next = pos + open.size() < xml.size() ? xml[pos + open.size()] : '\0';
    if (next != ' ' && next != '\t' && next != '\n' && next != '\r') continue;  // e.g. <links>, <joint_x
    const std::size_t end = xml.find('>', pos);
    const std::size_t q1 = xml.find("name=", pos);
    if (q1 == std::string::npos || q1 > end || q1 + 6 >= xml.size()) continue;
    const char quote = xml[q1 + 5];
    const std::size_t q2 = xml.find(quote, q1 + 6);
    if (q2 == std::string::npos) break;
    names.push_back(xml.substr(q1 + 6, q2 - q1 - 6));
  }
  return names;
}

/// The deepest nesting of elements in an XML text (a plain scan: comments, CDATA, declarations and quoted
/// attribute values skipped). TinyXML parses an element by recursion, and a deep enough nest overflows the
/// stack; a URDF is about 5 deep.
std::size_t xmlElementDepth(const std::string& x) {
  std::size_t depth = 0, deepest = 0;
  auto skipTo = [&](std::size_t from, const char* end) {
    const std::size_t e = x.find(end, from);
    return e == std::string::npos ? x.size() : e + std::strlen(end);
  };
  for (std::size_t i = x.find('<'); i < x.size(); i = x.find('<', i)) {
    if (x.compare(i, 4, "<!--") == 0) { i = skipTo(i + 4, "-->"); continue; }
    if (x.compare(i, 9, "<![CDATA[") == 0) { i = skipTo(i + 9, "]]>"); continue; }
    if (x.compare(i, 2, "<?") == 0 || x.compare(i, 2, "<!") == 0) { i = skipTo(i + 2, ">"); continue; }
    const bool closing = x.compare(i, 2, "</") == 0;
    std::size_t j = i + 1;
    for (char quote = 0; j < x.size() && (quote || x[j] != '>'); ++j)
      if (x[j] == '"' || x[j] == '\'') quote = quote == x[j] ? 0 : (quote ? quote : x[j]);
    const bool selfClosing = j < x.size() && x[j - 1] == '/';
    if (closing) depth -= depth > 0 ? 1 : 0;
    else if (!selfClosing) deepest = std::max(deepest, ++depth);
    i = j;
  }
  return deepest;
}

constexpr std::size_t kMaxXmlDepth = 100;

SE3 toSE3(const ::urdf::Pose& p) {
  const Quat Q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  return {Q.normalized().toRotationMatrix(), Vec3(p.position.x, p.position.y, p.position.z)};
}

/// urdfdom's model of the text, its console messages carried in the error when it fails. An unnamed robot
/// is named after the file (warning).
::urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& text, const std::string& source,
                                          std::vector<LoadWarning>& warnings) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw ModelError(source + ": the file is empty");
  if (xmlElementDepth(text) > kMaxXmlDepth)
    throw ModelError(source + ": not a valid URDF: its elements nest more than " + std::to_string(kMaxXmlDepth) +
                     " deep (a URDF is about 5; the XML parser recurses once per level)");
  bool renamed = false;
  const std::string xml = parsableUrdfText(text, fs::path(source).stem().string(), &renamed);
  if (renamed)
    warnings.push_back({"unnamed_robot", "robot", source + ": robot: the <robot> element has no name; named '" +
                                                      fs::path(source).stem().string() + "' after the file"});
  ::urdf::ModelInterfaceSharedPtr u;
  std::string messages;
  {
    std::lock_guard<std::mutex> lock(consoleMutex());
    CollectingHandler h;
    console_bridge::useOutputHandler(&h);
    try {
      u = ::urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      console_bridge::restorePreviousOutputHandler();
      throw ModelError(source + ": not a valid URDF: " + e.what());
    }
    console_bridge::restorePreviousOutputHandler();
    messages = h.text();
    if (h.errors()) u.reset();  // urdfdom skips what it cannot parse: a model without it would be wrong
  }
  if (!u) throw ModelError(source + ": not a valid URDF" + (messages.empty() ? "" : ": " + messages));
  return u;
}

LinkSpec linkSpecOf(const ::urdf::Link& l) {
  LinkSpec s;
  s.name = l.name;
  if (l.inertial) {
    const auto& in = *l.inertial;
    Mat3 I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const SE3 X = toSE3(in.origin);  // inertial frame in the link frame
    s.inertia = Inertia(in.mass, X.p, X.R * I * X.R.transpose());
  }
  return s;
}

JointSpecType jointTypeOf(const ::urdf::Joint& j, const std::string& source) {
  switch (j.type) {
    case ::urdf::Joint::FIXED: return JointSpecType::Fixed;
    case ::urdf::Joint::REVOLUTE: return JointSpecType::Revolute;
    case ::urdf::Joint::CONTINUOUS: return JointSpecType::Continuous;
    case ::urdf::Joint::PRISMATIC: return JointSpecType::Prismatic;
    case ::urdf::Joint::FLOATING:
      throw ModelError(source + ": joint '" + j.name + "': unsupported joint type 'floating' (only the root may float)");
    case ::urdf::Joint::PLANAR:
      throw ModelError(source + ": joint '" + j.name + "': unsupported joint type 'planar'");
    default:
      throw ModelError(source + ": joint '" + j.name + "': unknown joint type");
  }
}

JointSpec jointSpecOf(const ::urdf::Joint& j, const std::string& source) {
  JointSpec s;
  s.name = j.name;
  s.parent = j.parent_link_name;
  s.child = j.child_link_name;
  s.origin = toSE3(j.parent_to_joint_origin_transform);
  s.axis = Vec3(j.axis.x, j.axis.y, j.axis.z);
  s.type = jointTypeOf(j, source);
  if (j.limits) {
    if (s.type != JointSpecType::Continuous) {
      s.lower = j.limits->lower;
      s.upper = j.limits->upper;
    }
    // 0 is URDF's "no limit"; any other value is copied, so the builder rejects a negative one by name.
    if (j.limits->velocity != 0.0) s.velocity = j.limits->velocity;
    if (j.limits->effort != 0.0) s.effort = j.limits->effort;
    if (std::isnan(j.limits->velocity) || std::isnan(j.limits->effort)) s.velocity = std::nan("");
  }
  if (j.mimic) {
    s.mimic = j.mimic->joint_name;
    s.mimicMultiplier = j.mimic->multiplier;
    s.mimicOffset = j.mimic->offset;
  }
  return s;
}

/// The mesh files of every <visual> and <collision>, resolved; one warning for those that do not resolve
/// (kinematics and dynamics never need them).
void collectMeshes(const ::urdf::ModelInterface& u, const std::string& source,
                   const std::map<std::string, std::string>& packages, LoadReport& report) {
  const std::string base = fs::path(source).parent_path().string();
  int unresolved = 0;
  std::string first, firstUri;
  auto add = [&](const std::string& link, bool collision, const ::urdf::GeometrySharedPtr& g) {
    if (!g || g->type != ::urdf::Geometry::MESH) return;
    const auto* mesh = dynamic_cast<const ::urdf::Mesh*>(g.get());
    if (!mesh) return;
    MeshFile f{link, collision, mesh->filename, resolveResource(mesh->filename, base, packages)};
    if (f.path.empty() && unresolved++ == 0) {
      first = "link '" + link + "' " + (collision ? "<collision>" : "<visual>");
      firstUri = f.uri;
    }
    report.meshes.push_back(std::move(f));
  };
  std::vector<::urdf::LinkSharedPtr> links;
  u.getLinks(links);
  for (const auto& l : links) {
    for (const auto& v : l->visual_array) if (v) add(l->name, false, v->geometry);
    for (const auto& c : l->collision_array) if (c) add(l->name, true, c->geometry);
  }
  if (unresolved > 0)
    report.warnings.push_back({"unresolved_mesh", first, source + ": " + first + ": " + std::to_string(unresolved) +
                               " mesh file(s) do not resolve (first: '" + firstUri +
                               "'): the kinematics and dynamics do not need them; a side file's `packages:` or "
                               "ROS_PACKAGE_PATH resolves package:// paths"});
}

/// Calls add(element) for each element urdfdom parsed, in the file's declaration order first (urdfdom keeps
/// them in maps; the file's order gives a stable, readable body numbering), then any it did not find there.
template <class Get, class All, class Add>
void inDeclarationOrder(const std::string& xml, const std::string& tag, Get get, const All& all, Add add) {
  std::set<std::string> added;
  for (const auto& n : declarationOrder(xml, tag)) {
    auto e = get(n);
    if (e && added.insert(n).second) add(*e);
  }
  for (const auto& e : all)
    if (added.insert(e->name).second) add(*e);
}

Model buildFromUrdf(const std::string& xml, const std::string& source, const LoadOptions& options,
                    LoadReport& report, const std::string& rootLink = "") {
  const ::urdf::ModelInterfaceSharedPtr u = parseUrdf(xml, source, report.warnings);
  ModelBuilder b(source, u->getName());
  b.setInertiaTolerance(options.inertiaTolerance);
  b.setMimicPolicy(options.mimic);
  std::vector<::urdf::LinkSharedPtr> links;
  u->getLinks(links);
  inDeclarationOrder(xml, "link", [&](const std::string& n) { return u->getLink(n); }, links,
                     [&](const ::urdf::Link& l) { b.addLink(linkSpecOf(l)); });
  std::vector<::urdf::JointSharedPtr> joints;
  for (const auto& nj : u->joints_) joints.push_back(nj.second);
  inDeclarationOrder(xml, "joint", [&](const std::string& n) { return u->getJoint(n); }, joints,
                     [&](const ::urdf::Joint& j) { b.addJoint(jointSpecOf(j, source)); });
  Model m = b.build(options.root, rootLink);
  report.warnings.insert(report.warnings.end(), b.warnings().begin(), b.warnings().end());
  collectMeshes(*u, source, options.packages, report);
  return m;
}

/// Under strict, every warning is an error: one DescriptionError that lists them all.
void enforceStrict(const LoadOptions& options, const std::string& source, const LoadReport& report) {
  if (!options.strict || report.warnings.empty()) return;
  std::string what = source + ": strict: " + std::to_string(report.warnings.size()) + " warning(s) are errors:";
  for (const auto& w : report.warnings) what += "\n  [" + w.code + "] " + w.message;
  throw DescriptionError(what);
}

/// Hands the report to the caller (when asked for) after the strict check.
Model finish(Model m, const LoadOptions& options, const std::string& source, LoadReport& report) {
  enforceStrict(options, source, report);
  if (options.report) *options.report = std::move(report);
  return m;
}

// ---- side file -------------------------------------------------------------------------------------

SE3 placementOf(const Yaml& y) {
  const Vec3 xyz = y.has("xyz") ? y.child("xyz").vec3() : Vec3::Zero();
  const Vec3 rpy = y.has("rpy") ? y.child("rpy").vec3() : Vec3::Zero();
  return {rpyToMatrix(rpy[0], rpy[1], rpy[2]), xyz};
}

/// The frame of `link` (possibly merged into a body) and its placement in that body.
const Frame& linkFrame(const Model& m, const Yaml& y, const std::string& link) {
  for (const auto& f : m.frames)
    if (f.type == FrameType::Link && f.name == link) return f;
  y.fail("link '" + link + "' is not in the URDF");
}

void addFrame(Model& m, const Yaml& y, const std::string& name, FrameType type, const SE3& inLink, const Frame& lf) {
  if (m.has(Model::NameKind::Frame, name)) y.fail("frame name '" + name + "' is already used");
  m.frames.push_back({name, lf.body, lf.placement * inLink, type});
}

YAML::Node parseYaml(const std::string& path) { return config::parseYamlFile(path, config::readTextFile(path)); }

std::string urdfPathOf(const Yaml& top, const std::string& sidePath) {
  const fs::path rel = top.child("urdf").str();
  return (fs::path(sidePath).parent_path() / rel).lexically_normal().string();
}

bool isSideFile(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

std::map<std::string, MotorData> readMotorTypes(const Yaml& top) {
  std::map<std::string, MotorData> motorTypes;
  if (!top.has("motors")) return motorTypes;
  top.child("motors").forEachMapItem([&](const std::string& n, const Yaml& y) {
    y.allowOnly({"torque_constant", "rotor_inertia", "resistance", "inductance", "bus_voltage"});
    MotorData md;
    md.present = true;
    md.type = n;
    md.torque_constant = y.child("torque_constant").positive();
    md.rotor_inertia = y.child("rotor_inertia").positive();
    md.resistance = y.child("resistance").positive();
    md.inductance = y.child("inductance").positive();
    md.bus_voltage = y.child("bus_voltage").positive();
    motorTypes[n] = md;
  });
  return motorTypes;
}

/// The warning under which the loader held joint `n` fixed (a massless or inertialess moving leaf), or "".
std::string heldFixed(const LoadReport& report, const std::string& n) {
  for (const auto& w : report.warnings)
    if ((w.code == "massless_moving_leaf" || w.code == "inertialess_moving_leaf") && w.element == "joint '" + n + "'")
      return w.code;
  return "";
}

/// joints: one entry per moving joint of the URDF, its motor type and gear ratio.
void readJointMotors(Model& m, const Yaml& top, const std::map<std::string, MotorData>& motorTypes,
                     const LoadReport& report) {
  const Yaml joints = top.child("joints");
  joints.forEachMapItem([&](const std::string& n, const Yaml& y) {
    y.allowOnly({"motor", "gear_ratio"});
    Index b = kInvalidIndex;
    for (Index i = 1; i < m.nbodies; ++i)  // the moving joints (body 0's "root_joint" is not one)
      if (m.jointNames[i] == n) b = i;
    const std::string held = b == kInvalidIndex ? heldFixed(report, n) : "";
    if (!held.empty())
      y.fail("the loader holds this joint fixed (it moves no " + std::string(held == "massless_moving_leaf" ? "mass" : "moment of inertia about its axis") +
             ": warning " + held + "); remove the entry");
    if (b == kInvalidIndex) y.fail("no moving joint of that name in the URDF");
    const std::string type = y.child("motor").str();
    auto it = motorTypes.find(type);
    if (it == motorTypes.end()) y.child("motor").fail("unknown motor type '" + type + "' (not under motors)");
    MotorData md = it->second;
    md.gear_ratio = y.child("gear_ratio").positive();
    m.motors[b] = md;
  });
  for (Index b = 1; b < m.nbodies; ++b)
    if (!m.motors[b].present) joints.fail("joint '" + m.jointNames[b] + "' of the URDF has no entry");
}

/// force_sensors / imus: named frames on links. Returns each new frame's index through add(name, frame).
template <class Add>
void readSensorFrames(Model& m, const Yaml& top, const char* key, FrameType type, Add add) {
  if (!top.has(key)) return;
  top.child(key).forEachMapItem([&](const std::string& n, const Yaml& y) {
    y.allowOnly({"link", "xyz", "rpy"});
    const Frame copy = linkFrame(m, y.child("link"), y.child("link").str());
    addFrame(m, y, n, type, placementOf(y), copy);
    add(n, static_cast<Index>(m.frames.size() - 1));
  });
}

/// contacts: rectangles on links, optionally measured by a force sensor on the same body.
void readContacts(Model& m, const Yaml& top) {
  if (!top.has("contacts")) return;
  top.child("contacts").forEachMapItem([&](const std::string& n, const Yaml& y) {
    y.allowOnly({"link", "xyz", "rpy", "size", "sensor", "max_normal_force"});
    const Frame copy = linkFrame(m, y.child("link"), y.child("link").str());
    addFrame(m, y, n, FrameType::Contact, placementOf(y), copy);
    ContactSurface c;
    c.name = n;
    c.frame = static_cast<Index>(m.frames.size() - 1);
    const Yaml size = y.child("size");
    if (!size.node().IsSequence() || size.node().size() != 2) size.fail("must be a list of 2 numbers [x, y]");
    c.size_x = size.item(0).num();
    c.size_y = size.item(1).num();
    if (!(c.size_x > 0.0) || !(c.size_y > 0.0)) size.fail("sides must be > 0");
    if (y.has("max_normal_force")) {
      c.maxNormalForce = y.child("max_normal_force").num();
      if (!(c.maxNormalForce > 0.0) || !std::isfinite(c.maxNormalForce))
        y.child("max_normal_force").fail("must be a finite force > 0 (N)");
    }
    if (y.has("sensor")) {
      const std::string s = y.child("sensor").str();
      c.sensor = m.find(Model::NameKind::ForceSensor, s);
      if (c.sensor == kInvalidIndex) y.child("sensor").fail("unknown force sensor '" + s + "'");
      if (m.frames[m.forceSensors[c.sensor].frame].body != copy.body)
        y.child("sensor").fail("sensor '" + s + "' is not on the same body as the contact");
    }
    m.contacts.push_back(c);
  });
}

/// contact_geometry: the simulator's spheres.
void readContactGeometry(Model& m, const Yaml& top) {
  if (!top.has("contact_geometry")) return;
  top.child("contact_geometry").forEachListItem([&](const Yaml& y) {
    y.allowOnly({"link", "radius", "xyz"});
    const Frame& lf = linkFrame(m, y.child("link"), y.child("link").str());
    ContactSphere s;
    s.body = lf.body;
    s.center = lf.placement.act(y.has("xyz") ? y.child("xyz").vec3() : Vec3::Zero());
    s.radius = y.child("radius").positive();
    m.contactSpheres.push_back(s);
  });
}

/// A {joint: value} map of a posture, each a moving one-dof joint of the model; in a reach (`withOffset`)
/// a value may be [coefficient, offset].
std::vector<NamedPosture::JointValue> readJointValues(const Model& m, const Yaml& y, bool withOffset = false) {
  std::vector<NamedPosture::JointValue> out;
  y.forEachMapItem([&](const std::string& n, const Yaml& v) {
    const Index b = m.find(Model::NameKind::Joint, n);
    if (b == kInvalidIndex || !m.isActuated(b)) v.fail("no moving one-dof joint of that name in the URDF");
    if (withOffset && v.node().IsSequence()) {
      if (v.node().size() != 2) v.fail("must be a coefficient or [coefficient, offset]");
      out.push_back({b, v.item(0).num(), v.item(1).num()});
    } else if (withOffset) {
      out.push_back({b, v.num(), 0.0});
    } else {
      // A posture's angle outside the joint's limits would be clamped later without a word (sim/posture).
      const double q = v.num(), lo = m.lowerPositionLimit[m.idxQ[b]], hi = m.upperPositionLimit[m.idxQ[b]];
      if (q < lo || q > hi)
        v.fail(std::to_string(q) + " is outside the joint's limits [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      out.push_back({b, q, 0.0});
    }
  });
  return out;
}

/// A list of link names, as the bodies that carry them.
std::vector<Index> readLinkBodies(const Model& m, const Yaml& y) {
  std::vector<Index> out;
  y.forEachListItem([&](const Yaml& l) { out.push_back(linkFrame(m, l, l.str()).body); });
  return out;
}

/// postures: named postures (docs/robot-description.md); `sitting` is the one scenarios start from.
void readPostures(Model& m, const Yaml& top) {
  if (!top.has("postures")) return;
  top.child("postures").forEachMapItem([&](const std::string& n, const Yaml& y) {
    y.allowOnly({"joints", "seat", "overhang_link", "overhang", "hands"});
    NamedPosture p;
    p.name = n;
    if (y.has("joints")) p.joints = readJointValues(m, y.child("joints"));
    if (y.has("seat")) p.seatBodies = readLinkBodies(m, y.child("seat"));
    if (y.has("overhang_link")) {
      const Yaml l = y.child("overhang_link");
      p.overhangFrame = m.find(Model::NameKind::Frame, linkFrame(m, l, l.str()).name);
    }
    if (y.has("overhang")) {
      const Yaml o = y.child("overhang");
      if (!y.has("overhang_link")) o.fail("needs overhang_link (the frame it places)");
      p.overhang = o.num();
      if (std::abs(p.overhang) > 1.0) o.fail("must be a distance in m within [-1, 1]");  // num(): finite
    }
    if (y.has("hands")) {
      const Yaml h = y.child("hands");
      h.allowOnly({"links", "joints", "range"});
      p.reach.bodies = readLinkBodies(m, h.child("links"));
      p.reach.joints = readJointValues(m, h.child("joints"), true);
      const Yaml r = h.child("range");
      if (!r.node().IsSequence() || r.node().size() != 2) r.fail("must be a list of 2 numbers [lo, hi]");
      p.reach.lo = r.item(0).num();
      p.reach.hi = r.item(1).num();
      if (!(p.reach.lo < p.reach.hi)) r.fail("lo must be < hi");
    }
    m.postures.push_back(std::move(p));
  });
}

/// The first value dmc-model init left as a placeholder is an error naming its key.
void refusePlaceholders(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (n.IsScalar() && n.Scalar() == kFillIn)
    Yaml(n, file, key).fail(std::string("fill in this value (dmc-model init wrote the placeholder ") + kFillIn +
                            "; see docs/robot-description.md, \"Bringing up a new robot\")");
  if (n.IsMap())
    for (const auto& kv : n) refusePlaceholders(kv.second, file, (key.empty() ? "" : key + ".") + kv.first.as<std::string>());
  if (n.IsSequence())
    for (std::size_t i = 0; i < n.size(); ++i) refusePlaceholders(n[i], file, key + "[" + std::to_string(i) + "]");
}

/// packages: NAME (or NAME/dir prefix) -> folder relative to the side file.
std::map<std::string, std::string> readPackages(const Yaml& top, const std::string& sidePath) {
  std::map<std::string, std::string> packages;
  if (!top.has("packages")) return packages;
  top.child("packages").forEachMapItem([&](const std::string& n, const Yaml& y) {
    packages[n] = (fs::path(sidePath).parent_path() / y.str()).lexically_normal().string();
  });
  return packages;
}

/// mimic: independent | follow (the option, when the side file sets it).
MimicPolicy readMimic(const Yaml& top, MimicPolicy dflt) {
  if (!top.has("mimic")) return dflt;
  const std::string v = top.child("mimic").str();
  if (v == "independent") return MimicPolicy::Independent;
  if (v == "follow") return MimicPolicy::Follow;
  top.child("mimic").fail("must be 'independent' or 'follow' (is '" + v + "')");
}

Model loadSideFile(const std::string& path, const LoadOptions& given) {
  const YAML::Node root = parseYaml(path);
  const Yaml top(root, path, "");
  top.allowOnly({"format", "urdf", "root_link", "packages", "mimic", "motors", "joints", "force_sensors", "imus",
                 "contacts", "contact_geometry", "postures"});
  if (top.child("format").num() != 1.0) top.child("format").fail("unsupported format (this dmc reads format 1)");
  refusePlaceholders(root, path, "");
  const std::string urdfPath = urdfPathOf(top, path);
  if (!fs::is_regular_file(urdfPath)) top.child("urdf").fail(urdfPath + ": file does not exist");
  const std::string rootLink = top.has("root_link") ? top.child("root_link").str() : "";
  LoadOptions options = given;
  options.packages = readPackages(top, path);
  options.mimic = readMimic(top, given.mimic);
  LoadReport report;
  Model m = buildFromUrdf(config::readTextFile(urdfPath), urdfPath, options, report, rootLink);
  readJointMotors(m, top, readMotorTypes(top), report);
  readSensorFrames(m, top, "force_sensors", FrameType::Sensor,
                   [&](const std::string& n, Index f) { m.forceSensors.push_back({n, f}); });
  readSensorFrames(m, top, "imus", FrameType::Imu, [&](const std::string& n, Index f) { m.imus.push_back({n, f}); });
  readContacts(m, top);
  readContactGeometry(m, top);
  readPostures(m, top);
  return finish(std::move(m), options, path, report);
}

/// package://NAME/rest through the map (longest NAME or NAME/dir prefix), then ROS_PACKAGE_PATH.
std::string resolvePackage(const std::string& rest, const std::map<std::string, std::string>& packages) {
  std::error_code ec;
  std::size_t best = 0;
  std::string found;
  for (const auto& [key, dir] : packages) {
    const bool prefix = rest.size() > key.size() && rest.compare(0, key.size(), key) == 0 && rest[key.size()] == '/';
    if (!prefix || key.size() <= best) continue;
    best = key.size();
    found = (fs::path(dir) / rest.substr(key.size() + 1)).string();
  }
  if (!found.empty()) return fs::is_regular_file(found, ec) ? found : std::string();
  const char* env = std::getenv("ROS_PACKAGE_PATH");
  std::stringstream dirs(env ? env : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && fs::is_regular_file(fs::path(dir) / rest, ec)) return (fs::path(dir) / rest).string();
  return {};
}

}  // namespace

std::string parsableUrdfText(const std::string& xml, const std::string& fallbackName, bool* renamed) {
  if (renamed) *renamed = false;
  auto inComment = [&](std::size_t p) {
    const std::size_t open = xml.rfind("<!--", p);
    return open != std::string::npos && (xml.rfind("-->", p) == std::string::npos || xml.rfind("-->", p) < open);
  };
  std::size_t pos = xml.find("<robot");
  while (pos != std::string::npos && pos + 6 < xml.size() &&
         ((!std::isspace(static_cast<unsigned char>(xml[pos + 6])) && xml[pos + 6] != '>' && xml[pos + 6] != '/') ||
          inComment(pos)))
    pos = xml.find("<robot", pos + 1);
  if (pos == std::string::npos || pos + 6 >= xml.size()) return xml;
  const std::size_t end = xml.find('>', pos);
  const std::string tag = xml.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
  for (std::size_t n = tag.find("name"); n != std::string::npos; n = tag.find("name", n + 1)) {
    std::size_t k = n + 4;
    while (k < tag.size() && std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
    if (k < tag.size() && tag[k] == '=' && std::isspace(static_cast<unsigned char>(tag[n - 1]))) return xml;
  }
  if (renamed) *renamed = true;
  return xml.substr(0, pos + 6) + " name=\"" + fallbackName + "\"" + xml.substr(pos + 6);
}

std::string resolveResource(const std::string& uri, const std::string& baseDir,
                            const std::map<std::string, std::string>& packages) {
  std::error_code ec;
  const std::string pkg = "package://", file = "file://";
  if (uri.compare(0, pkg.size(), pkg) == 0) return resolvePackage(uri.substr(pkg.size()), packages);
  const fs::path p = uri.compare(0, file.size(), file) == 0 ? fs::path(uri.substr(file.size())) : fs::path(uri);
  const fs::path full = p.is_absolute() ? p : fs::path(baseDir) / p;
  return fs::is_regular_file(full, ec) ? full.lexically_normal().string() : std::string();
}

std::string requireResource(const std::string& uri, const std::string& baseDir,
                            const std::map<std::string, std::string>& packages) {
  const std::string p = resolveResource(uri, baseDir, packages);
  if (p.empty())
    throw DescriptionError("'" + uri + "': the file does not resolve (package:// through the side file's "
                           "`packages:` map, then ROS_PACKAGE_PATH; other paths relative to the URDF)");
  return p;
}

Model loadUrdf(const std::string& path, const LoadOptions& options) {
  LoadReport report;
  return finish(buildFromUrdf(config::readTextFile(path), path, options, report), options, path, report);
}

Model loadUrdfString(const std::string& xml, const std::string& source, const LoadOptions& options) {
  LoadReport report;
  return finish(buildFromUrdf(xml, source, options, report), options, source, report);
}

Model loadRobot(const std::string& path, const LoadOptions& options) {
  return isSideFile(path) ? loadSideFile(path, options) : loadUrdf(path, options);
}

std::string resolveUrdfPath(const std::string& path) {
  if (!isSideFile(path)) return path;
  const Yaml top(parseYaml(path), path, "");
  return urdfPathOf(top, path);
}

}  // namespace dmc::urdf
