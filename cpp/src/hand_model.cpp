// HandModel: the URDF hand as one thing. Each query makes its own
// FingerWorkspace (KDL solvers are not shareable), so every method is const
// and safe from several threads.
#include "graspopt/hand_model.hpp"

#include "graspopt/errors.hpp"
#include "input_file.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace graspopt {
namespace {

std::string spec_field(size_t i, const std::string& key) { return "fingers[" + std::to_string(i) + "]." + key; }

// The contact's shape of one finger (TipContact::shape): an index into the
// last link's shapes, or -1 when it has none.
int choose_contact_shape(const Finger& finger, const std::vector<Shape>& last, const FingerSpec& spec, size_t i) {
  const std::string field = spec_field(i, "contact.shape");
  if (spec.contact.shape) {
    if (const int* k = std::get_if<int>(&*spec.contact.shape)) {
      int count = 0;
      for (size_t m = 0; m < last.size(); ++m) {
        if (last[m].source().link != spec.tip) continue;
        ++count;
        if (last[m].source().index == *k) return static_cast<int>(m);
      }
      throw FieldError(field, "the tip link " + in_quotes(spec.tip) + " has no <collision> element " + std::to_string(*k) +
                                  " (it has " + std::to_string(count) + ", counted from 0 in the URDF's order)");
    }
    const std::string& name = std::get<std::string>(*spec.contact.shape);
    if (name.empty()) throw FieldError(field, "expected a <collision> element's name, got an empty string");
    int found = -1;
    for (size_t m = 0; m < last.size(); ++m) {
      if (last[m].source().name != name) continue;
      if (found >= 0)
        throw FieldError(field, "two <collision> elements named " + in_quotes(name) + " (links " +
                                    in_quotes(last[found].source().link) + " and " + in_quotes(last[m].source().link) +
                                    "): give the tip link's element by its index instead");
      found = static_cast<int>(m);
    }
    if (found < 0)
      throw FieldError(field, "no <collision name=" + in_quotes(name) + "> on the tip link " + in_quotes(spec.tip) +
                                  " or a link fixed to it");
    return found;
  }
  // The default: of the tip link's own shapes (all the last link's when it
  // has none), the one the centre lies deepest in, else the nearest.
  bool own = false;
  for (const Shape& s : last) own = own || s.source().link == spec.tip;
  const std::vector<Pose> frames = link_frames(finger, Pose::Identity(), Eigen::VectorXd::Zero(finger.joints()));
  const Eigen::Vector3d centre = frames[frames.size() - 2].inverse() * frames.back() * spec.contact.centre;
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (size_t m = 0; m < last.size(); ++m) {
    if (own && last[m].source().link != spec.tip) continue;
    const double d = signed_distance(last[m], centre);
    if (d < best_distance) best = static_cast<int>(m), best_distance = d;
  }
  return best;
}

}  // namespace

HandModel::HandModel(std::string urdf, std::string palm, std::vector<FingerSpec> specs, UrdfHandParts parts,
                     const IkOptions& ik_options)
    : urdf_(std::move(urdf)),
      palm_(std::move(palm)),
      specs_(std::move(specs)),
      fingers_(std::move(parts.fingers)),
      geometry_(std::move(parts.geometry)),
      couplings_(std::move(parts.couplings)) {
  if (specs_.size() != fingers_.size())
    throw std::invalid_argument("fingers: " + std::to_string(specs_.size()) + " specs for " +
                                std::to_string(fingers_.size()) + " fingers");
  for (size_t i = 0; i < specs_.size(); ++i) {
    const FingerSpec& s = specs_[i];
    if (!s.name.empty()) fingers_[i] = fingers_[i].renamed(s.name);
    if (!s.contact.centre.allFinite()) throw FieldError(spec_field(i, "contact.centre"), "expected finite numbers");
    if (!(std::isfinite(s.contact.radius) && s.contact.radius >= 0.0))
      throw FieldError(spec_field(i, "contact.radius"), "expected a finite number >= 0");
    if (s.rest) {
      if (s.rest->size() != fingers_[i].joints())
        throw FieldError(spec_field(i, "rest"), "expected " + std::to_string(fingers_[i].joints()) +
                                                    " angles (one per joint of finger " + fingers_[i].name() + "), got " +
                                                    std::to_string(s.rest->size()));
      if (!s.rest->allFinite()) throw FieldError(spec_field(i, "rest"), "expected finite angles");
    }
    ik_.emplace_back(fingers_[i], ik_options);
    const std::vector<Shape> none;
    const auto& links = geometry_.links;
    contact_shapes_.push_back(choose_contact_shape(
        fingers_[i], i < links.size() && !links[i].empty() ? links[i].back() : none, s, i));
  }
}

int HandModel::contact_shape(int i) const {
  finger(i);
  return contact_shapes_[static_cast<size_t>(i)];
}

const Finger& HandModel::finger(int i) const {
  if (i < 0 || i >= size())
    throw std::invalid_argument("finger index " + std::to_string(i) + ": the hand has " + std::to_string(size()) +
                                " fingers");
  return fingers_[i];
}

Eigen::Matrix3Xd HandModel::joint_points(int i, const Eigen::VectorXd& q, const Pose& base) const {
  const Finger& f = finger(i);
  if (q.size() != f.joints())
    throw std::invalid_argument("q: expected " + std::to_string(f.joints()) + " angles, got " + std::to_string(q.size()));
  FingerWorkspace ws(f);
  Eigen::Matrix3Xd points(3, f.segments() + 1);
  link_points(f, ws, base, q, points);
  return points;
}

Pose HandModel::tip_frame(int i, const Eigen::VectorXd& q, const Pose& base) const {
  const Finger& f = finger(i);
  return link_frames(f, base, q).back();
}

Eigen::Vector3d HandModel::contact_centre(int i, const Eigen::VectorXd& q, const Pose& base) const {
  return tip_frame(i, q, base) * specs_[i].contact.centre;
}

Eigen::Vector3d HandModel::contact_point(int i, const Eigen::VectorXd& q, const Eigen::Vector3d& inward_normal,
                                         const Pose& base) const {
  return contact_centre(i, q, base) + specs_[i].contact.radius * inward_normal;
}

Eigen::MatrixXd HandModel::contact_jacobian(int i, const Eigen::VectorXd& q, const Pose& base) const {
  return point_jacobian(i, q, finger(i).segments() - 1, contact_centre(i, q, base), base);
}

Eigen::MatrixXd HandModel::point_jacobian(int i, const Eigen::VectorXd& q, int link, const Eigen::Vector3d& point,
                                          const Pose& base) const {
  const Finger& f = finger(i);
  FingerWorkspace ws(f);
  return graspopt::point_jacobian(f, ws, base, q, link, point);
}

Eigen::MatrixXd HandModel::joint_inertia(int i, const Eigen::VectorXd& q) const {
  const Finger& f = finger(i);
  FingerWorkspace ws(f);
  return graspopt::joint_inertia(f, ws, q);
}

Eigen::VectorXd HandModel::gravity_torques(int i, const Eigen::VectorXd& q, const Eigen::Vector3d& gravity,
                                           const Pose& base) const {
  const Finger& f = finger(i);
  FingerWorkspace ws(f);
  return graspopt::gravity_torques(f, ws, base, q, gravity);
}

GeneralIkResult HandModel::inverse_kinematics(int i, const Eigen::Vector3d& target, const Eigen::Vector3d& inward_normal,
                                              const Pose& base) const {
  finger(i);
  const TipContact& c = specs_[i].contact;
  if (c.radius > 0.0 && !(std::abs(inward_normal.norm() - 1.0) <= 1e-6))
    throw std::invalid_argument("inward_normal: expected a unit vector (a sphere contact's centre goes to target - r n)");
  return ik_[i].solve(base, c.centre, target - c.radius * inward_normal, specs_[i].rest);
}

Clearance HandModel::finger_finger(const std::vector<Eigen::VectorXd>& q, const Pose& base) const {
  return finger_finger_clearance(fingers_, geometry_, q, base);
}

Clearance HandModel::finger_palm(const std::vector<Eigen::VectorXd>& q, const Pose& base) const {
  return finger_palm_clearance(fingers_, geometry_, q, base);
}

std::vector<Clearance> HandModel::finger_object(int i, const Eigen::VectorXd& q, const std::vector<Shape>& object,
                                                const Pose& object_pose, const Pose& base) const {
  return finger_object_clearances(fingers_, geometry_, i, q, base, object, object_pose);
}

std::vector<Clearance> HandModel::finger_object_except_contact(int i, const Eigen::VectorXd& q,
                                                               const std::vector<Shape>& object, const Pose& object_pose,
                                                               const Pose& base) const {
  return finger_object_clearances(fingers_, geometry_, i, q, base, object, object_pose, contact_shape(i));
}

Clearance HandModel::palm_object(const std::vector<Shape>& object, const Pose& object_pose, const Pose& base) const {
  return palm_object_clearance(geometry_, base, object, object_pose);
}

HandModel load_hand(const std::string& path, const std::string& palm, const std::vector<FingerSpec>& fingers,
                    const IkOptions& ik_options, const std::string& srdf) {
  std::vector<std::string> tips;
  for (const FingerSpec& f : fingers) tips.push_back(f.tip);
  UrdfHandParts parts = load_urdf_hand_parts(path, palm, tips);
  if (!srdf.empty()) parts.geometry.disabled = read_srdf_disabled_pairs(srdf);
  return HandModel(path, palm, fingers, std::move(parts), ik_options);
}

HandModel load_hand(const std::vector<UrdfFingerSource>& sources, std::vector<FingerSpec> fingers,
                    const IkOptions& ik_options) {
  if (sources.size() != fingers.size())
    throw std::invalid_argument("fingers: " + std::to_string(fingers.size()) + " specs for " +
                                std::to_string(sources.size()) + " sources");
  for (size_t i = 0; i < fingers.size(); ++i) {
    if (fingers[i].tip.empty()) fingers[i].tip = sources[i].tip;
    if (fingers[i].tip != sources[i].tip)
      throw FieldError(spec_field(i, "tip"), "the spec's tip " + in_quotes(fingers[i].tip) + " is not its source's " +
                                                 in_quotes(sources[i].tip));
    const std::string name = fingers[i].name.empty() ? fingers[i].tip : fingers[i].name;
    for (size_t k = 0; k < i; ++k)
      if ((fingers[k].name.empty() ? fingers[k].tip : fingers[k].name) == name)
        throw FieldError(spec_field(i, "name"), "finger " + std::to_string(k + 1) + " is named " + in_quotes(name) +
                                                    " too: name each finger apart (copies of one URDF share their "
                                                    "tip link's name, and outputs call a finger by its name)");
  }
  UrdfHandParts parts = load_urdf_hand_parts(sources);
  return HandModel("", "", std::move(fingers), std::move(parts), ik_options);
}

namespace {

// The five predefined XML entities and numeric character references (ASCII).
std::string xml_unescape(const std::string& s, const std::string& where) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    const size_t end = s.find(';', i);
    if (end == std::string::npos) throw SrdfError(where + ": an '&' without ';' in " + in_quotes(s));
    const std::string name = s.substr(i + 1, end - i - 1);
    if (name == "amp") out += '&';
    else if (name == "lt") out += '<';
    else if (name == "gt") out += '>';
    else if (name == "quot") out += '"';
    else if (name == "apos") out += '\'';
    else if (name.size() > 1 && name[0] == '#') {
      const bool hex = name[1] == 'x';
      const long c = std::strtol(name.c_str() + (hex ? 2 : 1), nullptr, hex ? 16 : 10);
      if (c <= 0 || c > 127) throw SrdfError(where + ": character reference &" + name + "; is not ASCII");
      out += static_cast<char>(c);
    } else {
      throw SrdfError(where + ": unknown entity &" + name + ";");
    }
    i = end;
  }
  return out;
}

}  // namespace

DisabledPairs srdf_disabled_pairs_from_string(const std::string& xml) {
  DisabledPairs pairs;
  const std::string tag = "<disable_collisions";
  size_t at = 0;
  int element = 0;
  while (true) {
    const size_t comment = xml.find("<!--", at), open = xml.find(tag, at);
    if (open == std::string::npos) break;
    if (comment != std::string::npos && comment < open) {  // skip the comment, whatever it holds
      const size_t end = xml.find("-->", comment + 4);
      if (end == std::string::npos) break;
      at = end + 3;
      continue;
    }
    const size_t after = open + tag.size();
    if (after < xml.size() && !std::isspace(static_cast<unsigned char>(xml[after])) && xml[after] != '/' &&
        xml[after] != '>') {  // another element whose name starts so
      at = after;
      continue;
    }
    const size_t close = xml.find('>', after);
    if (close == std::string::npos) throw SrdfError("srdf: <disable_collisions> " + std::to_string(element) + " is not closed");
    const std::string where = "srdf: <disable_collisions> " + std::to_string(element);
    // Its attributes: name = "value" or 'value'.
    std::string link1, link2;
    bool has1 = false, has2 = false;
    size_t i = after;
    while (i < close) {
      while (i < close && (std::isspace(static_cast<unsigned char>(xml[i])) || xml[i] == '/')) ++i;
      if (i >= close) break;
      const size_t name_start = i;
      while (i < close && xml[i] != '=' && !std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
      const std::string name = xml.substr(name_start, i - name_start);
      while (i < close && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
      if (i >= close || xml[i] != '=') throw SrdfError(where + ": attribute " + in_quotes(name) + " has no value");
      ++i;
      while (i < close && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
      if (i >= close || (xml[i] != '"' && xml[i] != '\'')) throw SrdfError(where + ": attribute " + in_quotes(name) + "'s value is not quoted");
      const char q = xml[i];
      const size_t value_end = xml.find(q, i + 1);
      if (value_end == std::string::npos || value_end > close) throw SrdfError(where + ": attribute " + in_quotes(name) + " is not closed");
      const std::string value = xml_unescape(xml.substr(i + 1, value_end - i - 1), where);
      if (name == "link1") link1 = value, has1 = true;
      if (name == "link2") link2 = value, has2 = true;
      i = value_end + 1;
    }
    if (!has1 || !has2 || link1.empty() || link2.empty())
      throw SrdfError(where + ": expected both link1 and link2 (link names)");
    pairs.add(link1, link2);
    ++element;
    at = close + 1;
  }
  return pairs;
}

DisabledPairs read_srdf_disabled_pairs(const std::string& path) {
  std::string text;
  try {
    text = internal::read_input_file(path, kMaxSrdfFileBytes, "an SRDF file");
  } catch (const internal::InputFileError& e) {
    throw SrdfError("srdf: cannot open file " + in_quotes(path) + ": " + e.what());
  }
  try {
    return srdf_disabled_pairs_from_string(text);
  } catch (const SrdfError& e) {
    throw SrdfError(std::string(e.what()).replace(0, 6, "srdf: file " + in_quotes(path) + ":"));
  }
}

}  // namespace graspopt
