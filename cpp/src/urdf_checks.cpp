#include "urdf_checks.hpp"

#include "graspopt/errors.hpp"
#include "graspopt/urdf_hand.hpp"

#include <tinyxml.h>
#include <urdf_exception/exception.h>
#include <urdf_model/model.h>
#include <urdf_model/pose.h>
#include <urdf_model/utils.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <vector>

namespace graspopt::internal {
namespace {

// ---------------------------------------------------------------------------------------------
// scan_xml: TinyXML 2.6.2's parser (tinyxmlparser.cpp, as Debian 12 ships it), without building
// nodes. Each step below names the TinyXML function it follows. TinyXML's null pointer (an error:
// the whole parse unwinds and stops) is kNull; a position at the end of the text is its NUL.
constexpr std::size_t kNull = std::string_view::npos;

// TiXmlBase::utf8ByteTable: how far GetChar steps from a byte in UTF-8 mode.
int utf8_step(unsigned char b) {
  if (b >= 0xc2 && b <= 0xdf) return 2;
  if (b >= 0xe0 && b <= 0xef) return 3;
  if (b >= 0xf0 && b <= 0xf4) return 4;
  return 1;
}

class Scanner {
 public:
  Scanner(std::string_view text, const XmlLimits& limits)
      : s_(text.substr(0, std::min(text.size(), text.find('\0')))), limits_(limits) {}  // TinyXML reads a C string

  XmlScan run() {
    if (s_.empty()) return scan_;
    if (at(0) == 0xef && at(1) == 0xbb && at(2) == 0xbf) utf8_ = true;  // TiXmlDocument::Parse: a byte-order mark
    bool encoding_known = utf8_;
    std::size_t p = skip_white(0);
    while (p != kNull && at(p)) {
      if (open_.empty()) {  // TiXmlDocument::Parse: nodes only; anything else ends the document
        if (at(p) != '<') break;
      } else if (at(p) != '<') {  // TiXmlElement::ReadValue: text
        node(p);
        p = skip_white(text(p));
        continue;
      } else if (equal(p, "</", false)) {  // TiXmlElement::Parse: "</name", white space, '>', else an error
        const std::string_view name = open_.back();
        if (s_.compare(p + 2, name.size(), name) != 0) break;
        const std::size_t end = skip_white(p + 2 + name.size());
        if (end == kNull || at(end) != '>') break;
        open_.pop_back();
        p = skip_white(end + 1);
        continue;
      }
      const bool at_document = open_.empty();
      std::string encoding;
      bool declaration = false;
      p = parse_node(p, declaration, encoding);
      if (declaration && at_document && !encoding_known) {  // TiXmlDocument::Parse: the declaration's encoding
        encoding_known = true;
        utf8_ = encoding.empty() || starts_with_nocase(encoding, "utf-8") || starts_with_nocase(encoding, "utf8");
      }
      p = skip_white(p);
    }
    return scan_;
  }

 private:
  std::string_view s_;
  XmlLimits limits_;
  bool utf8_ = false;  // TIXML_ENCODING_UTF8; otherwise unknown or legacy, which step one byte
  XmlScan scan_;
  std::vector<std::string_view> open_;  // the names of the elements open, outermost first

  unsigned char at(std::size_t i) const { return i < s_.size() ? static_cast<unsigned char>(s_[i]) : 0; }
  // TiXmlBase::IsWhiteSpace, IsAlpha, IsAlphaNum (every byte from 127 up counts as a letter).
  static bool white(unsigned char c) { return std::isspace(c) || c == '\n' || c == '\r'; }
  static bool alpha(unsigned char c) { return c < 127 ? std::isalpha(c) != 0 : true; }
  static bool alnum(unsigned char c) { return c < 127 ? std::isalnum(c) != 0 : true; }
  static bool starts_with_nocase(const std::string& s, std::string_view tag) {
    if (s.size() < tag.size()) return false;
    for (std::size_t k = 0; k < tag.size(); ++k)
      if (std::tolower(static_cast<unsigned char>(s[k])) != std::tolower(static_cast<unsigned char>(tag[k]))) return false;
    return true;
  }
  // TiXmlBase::StringEqual: `tag` is a prefix of the text at p.
  bool equal(std::size_t p, std::string_view tag, bool ignore_case) const {
    for (std::size_t k = 0; k < tag.size(); ++k) {
      const unsigned char c = at(p + k), t = static_cast<unsigned char>(tag[k]);
      if (!c || (ignore_case ? std::tolower(c) != std::tolower(t) : c != t)) return false;
    }
    return true;
  }

  int line(std::size_t p) const {
    return 1 + static_cast<int>(std::count(s_.begin(), s_.begin() + static_cast<std::ptrdiff_t>(std::min(p, s_.size())), '\n'));
  }
  [[noreturn]] void fail(std::size_t p, const std::string& what) const {
    throw UrdfTextError("line " + std::to_string(line(p)) + ": " + what);
  }
  void node(std::size_t p) {
    if (++scan_.nodes > limits_.nodes)
      fail(p, "more than " + std::to_string(limits_.nodes) + " XML nodes (elements, attributes, texts, comments)");
  }

  // TiXmlBase::SkipWhiteSpace (in UTF-8 mode the three byte-order-mark-like sequences count as white space).
  std::size_t skip_white(std::size_t p) const {
    if (p == kNull || !at(p)) return kNull;
    for (;;) {
      if (utf8_ && at(p) == 0xef &&
          ((at(p + 1) == 0xbb && at(p + 2) == 0xbf) || (at(p + 1) == 0xbf && (at(p + 2) == 0xbe || at(p + 2) == 0xbf)))) {
        p += 3;
      } else if (at(p) && white(at(p))) {
        ++p;
      } else {
        return p;
      }
    }
  }

  // TiXmlBase::GetEntity at '&': where the character ends; kNull where TinyXML gives up.
  // (A numeric entity runs to the first ';' and only its digits after the last 'x' or '#' are checked.)
  std::size_t entity(std::size_t p, std::string* value) const {
    if (at(p + 1) == '#' && at(p + 2)) {
      const bool hex = at(p + 2) == 'x';
      if (hex && !at(p + 3)) return kNull;
      const std::size_t q = s_.find(';', p + (hex ? 3 : 2));
      if (q == std::string_view::npos) return kNull;
      unsigned long ucs = 0;
      unsigned mult = 1;
      for (std::size_t k = q - 1; at(k) != (hex ? 'x' : '#'); --k) {
        const unsigned char c = at(k);
        unsigned digit;
        if (c >= '0' && c <= '9') digit = c - '0';
        else if (hex && c >= 'a' && c <= 'f') digit = c - 'a' + 10;
        else if (hex && c >= 'A' && c <= 'F') digit = c - 'A' + 10;
        else return kNull;
        ucs += mult * digit;
        mult *= hex ? 16 : 10;
      }
      if (value) value->push_back(static_cast<char>(ucs));  // outside UTF-8 mode (where it is asked for)
      return q + 1;
    }
    static constexpr std::array<std::pair<std::string_view, char>, 5> named{
        {{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}}};
    for (const auto& [name, c] : named)
      if (s_.compare(p, name.size(), name) == 0) {
        if (value) value->push_back(c);
        return p + name.size();
      }
    return p + 1;  // an unknown entity: TinyXML drops the '&' from the value
  }

  // TiXmlBase::GetChar: in UTF-8 mode a lead byte takes the bytes after it, whatever they are.
  std::size_t character(std::size_t p, std::string* value) const {
    const int step = utf8_ ? utf8_step(at(p)) : 1;
    if (step == 1) {
      if (at(p) == '&') return entity(p, value);
      if (value) value->push_back(static_cast<char>(at(p)));
      return p + 1;
    }
    if (p + static_cast<std::size_t>(step) > s_.size()) fail(p, "the text ends inside a UTF-8 character");
    if (value) value->append(s_.substr(p, static_cast<std::size_t>(step)));
    return p + static_cast<std::size_t>(step);
  }

  // TiXmlBase::ReadName.
  std::size_t name(std::size_t p) const {
    if (p == kNull || !at(p) || !(alpha(at(p)) || at(p) == '_')) return kNull;
    while (at(p) && (alnum(at(p)) || at(p) == '_' || at(p) == '-' || at(p) == '.' || at(p) == ':')) ++p;
    return p;
  }

  // TiXmlAttribute::Parse: past the value; kNull on an error. Its decoded value into `value` if asked.
  std::size_t attribute(std::size_t p, std::string* value) const {
    p = skip_white(p);
    if (p == kNull || !at(p)) return kNull;
    p = name(p);
    if (p == kNull || !at(p)) return kNull;
    p = skip_white(p);
    if (p == kNull || at(p) != '=') return kNull;
    p = skip_white(p + 1);
    if (p == kNull || !at(p)) return kNull;
    if (value) value->clear();
    const unsigned char quote = at(p);
    if (quote == '\'' || quote == '"') {  // TiXmlBase::ReadText up to the quote, keeping white space
      for (++p; p != kNull && at(p) && at(p) != quote;) p = character(p, value);
      return end_of_text(p);
    }
    while (at(p) && !white(at(p)) && at(p) != '/' && at(p) != '>') {
      if (at(p) == '\'' || at(p) == '"') return kNull;
      if (value) value->push_back(static_cast<char>(at(p)));
      ++p;
    }
    return p;
  }

  // The end of TiXmlBase::ReadText at `p`, its end tag (one character here): past it, or kNull
  // when the text ran out or nothing follows the end tag.
  std::size_t end_of_text(std::size_t p) const { return p != kNull && at(p) && at(p + 1) ? p + 1 : kNull; }

  // TiXmlText::Parse of text (white space condensed, TinyXML's default): at the next '<'.
  std::size_t text(std::size_t p) const {
    p = skip_white(p);
    while (p != kNull && at(p) && at(p) != '<') p = white(at(p)) ? p + 1 : character(p, nullptr);
    p = end_of_text(p);
    return p == kNull ? kNull : p - 1;
  }

  // TiXmlNode::Identify, then the node's Parse. An element's start tag opens it (pushed on open_)
  // unless it ends with "/>".
  std::size_t parse_node(std::size_t p, bool& declaration, std::string& encoding) {
    node(p);
    if (equal(p, "<?xml", true)) {  // TiXmlDeclaration::Parse
      declaration = true;
      for (p += 5; p != kNull && at(p);) {
        if (at(p) == '>') return p + 1;
        p = skip_white(p);
        if (p == kNull || !at(p)) break;
        if (equal(p, "version", true) || equal(p, "standalone", true)) {
          p = attribute(p, nullptr);
        } else if (equal(p, "encoding", true)) {
          std::string value;
          p = attribute(p, &value);
          encoding = value.substr(0, value.find('\0'));
        } else {
          while (at(p) && at(p) != '>' && !white(at(p))) ++p;
        }
      }
      return kNull;
    }
    if (equal(p, "<!--", false)) {  // TiXmlComment::Parse: to "-->" or the end
      const std::size_t end = s_.find("-->", p + 4);
      return end == std::string_view::npos ? s_.size() : end + 3;
    }
    if (equal(p, "<![CDATA[", false)) {  // TiXmlText::Parse of CDATA, then ReadText of its "]]>"
      const std::size_t end = s_.find("]]>", p + 9);
      return end == std::string_view::npos || !at(end + 3) ? kNull : end + 3;
    }
    if (!equal(p, "<!", false) && (alpha(at(p + 1)) || at(p + 1) == '_')) return start_tag(p);
    // TiXmlUnknown::Parse: up to the first '>'
    for (++p; at(p) && at(p) != '>';) ++p;
    return at(p) == '>' ? p + 1 : p;
  }

  // TiXmlElement::Parse up to its content.
  std::size_t start_tag(std::size_t p) {
    const int depth = static_cast<int>(open_.size()) + 1;
    scan_.depth = std::max(scan_.depth, depth);
    if (depth > limits_.depth)
      fail(p, "elements nested deeper than " + std::to_string(limits_.depth) +
                  " (a URDF's deepest, robot/link/collision/geometry/box, is 5)");
    const std::size_t begin = skip_white(p + 1);
    p = name(begin);
    if (p == kNull || !at(p)) return kNull;
    const std::string_view element = s_.substr(begin, p - begin);
    int attributes = 0;
    while (p != kNull && at(p)) {
      p = skip_white(p);
      if (p == kNull || !at(p)) return kNull;
      if (at(p) == '/') return at(p + 1) == '>' ? p + 2 : kNull;
      if (at(p) == '>') {
        open_.push_back(element);
        return p + 1;
      }
      if (++attributes > limits_.attributes)
        fail(p, "element <" + std::string(element.substr(0, 40)) + "> has more than " +
                    std::to_string(limits_.attributes) + " attributes");
      scan_.attributes = std::max(scan_.attributes, attributes);
      node(p);
      p = attribute(p, nullptr);
      if (p == kNull || !at(p)) return kNull;
    }
    return kNull;
  }
};

// ---------------------------------------------------------------------------------------------
// The numbers graspopt uses, read as urdfdom reads them (urdf::strToDouble, urdf::Vector3::init).

std::string shown(const char* value) {
  const std::string v(value);
  return v.size() <= 40 ? v : v.substr(0, 40) + "...";
}

struct Where {
  int line;
  std::string owner;  // "link 'a'", "joint 'j'"
  std::string message(const std::string& what) const {
    return "line " + std::to_string(line) + ": " + owner + ": " + what;
  }
};

[[noreturn]] void refuse(const TiXmlElement& e, const std::string& owner, const std::string& what) {
  throw UrdfTextError(Where{e.Row(), owner}.message(what));
}

std::string tag(const TiXmlElement& e, const char* attribute, const char* value) {
  return "<" + std::string(e.Value()) + " " + attribute + "=\"" + shown(value) + "\">";
}

enum class Sign { Any, NonNegative };

// One number; `required` attributes must be there (urdfdom otherwise drops the element).
void number(const TiXmlElement& e, const char* attribute, const std::string& owner, bool required, Sign sign = Sign::Any) {
  const char* v = e.Attribute(attribute);
  if (!v) {
    if (required) refuse(e, owner, "<" + std::string(e.Value()) + "> has no " + attribute + " attribute");
    return;
  }
  double x = std::numeric_limits<double>::quiet_NaN();
  try {
    x = urdf::strToDouble(v);
  } catch (const std::runtime_error&) {
  }
  if (!std::isfinite(x)) refuse(e, owner, tag(e, attribute, v) + ": expected a finite number (such as 0.25 or 1e-3)");
  if (sign == Sign::NonNegative && x < 0.0) refuse(e, owner, tag(e, attribute, v) + ": expected a number >= 0");
}

// Three numbers separated by spaces.
void vector3(const TiXmlElement& e, const char* attribute, const std::string& owner, bool required,
             Sign sign = Sign::Any) {
  const char* v = e.Attribute(attribute);
  if (!v) {
    if (required) refuse(e, owner, "<" + std::string(e.Value()) + "> has no " + attribute + " attribute");
    return;
  }
  urdf::Vector3 x(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  try {
    x.init(v);
  } catch (const std::runtime_error&) {  // urdf::ParseError
    x.x = std::numeric_limits<double>::quiet_NaN();
  }
  if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z))
    refuse(e, owner, tag(e, attribute, v) + ": expected three finite numbers separated by spaces");
  if (sign == Sign::NonNegative && (x.x < 0.0 || x.y < 0.0 || x.z < 0.0))
    refuse(e, owner, tag(e, attribute, v) + ": expected numbers >= 0");
}

void origin(const TiXmlElement& parent, const std::string& owner) {
  if (const TiXmlElement* o = parent.FirstChildElement("origin")) {
    vector3(*o, "xyz", owner, false);
    vector3(*o, "rpy", owner, false);
  }
}

// A <link>'s <inertial> and <collision> elements, as urdfdom's parseInertial and parseCollision read them.
void check_link(const TiXmlElement& link, UrdfLinkCounts& counts) {
  const char* name = link.Attribute("name");
  if (!name) refuse(link, "a <link>", "it has no name attribute");
  const std::string owner = "link " + in_quotes(name);
  if (const TiXmlElement* in = link.FirstChildElement("inertial")) {
    const std::string where = owner + " <inertial>";
    origin(*in, where);
    const TiXmlElement* mass = in->FirstChildElement("mass");
    if (!mass) refuse(*in, where, "it has no <mass value=...>");
    number(*mass, "value", where, true, Sign::NonNegative);
    const TiXmlElement* inertia = in->FirstChildElement("inertia");
    if (!inertia) refuse(*in, where, "it has no <inertia ixx=... iyy=... izz=... ixy=... ixz=... iyz=...>");
    for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) number(*inertia, a, where, true);
  }
  std::size_t collisions = 0;
  for (const TiXmlElement* c = link.FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
    ++collisions;
    const std::string where = owner + " <collision>";
    origin(*c, where);
    const TiXmlElement* geometry = c->FirstChildElement("geometry");
    if (!geometry) refuse(*c, where, "it has no <geometry>");
    const TiXmlElement* shape = geometry->FirstChildElement();
    if (!shape) refuse(*geometry, where, "its <geometry> names no shape (box, cylinder, sphere or mesh)");
    const std::string type = shape->Value();
    if (type == "box") {
      vector3(*shape, "size", where, true, Sign::NonNegative);
    } else if (type == "sphere") {
      number(*shape, "radius", where, true, Sign::NonNegative);
    } else if (type == "cylinder") {
      number(*shape, "length", where, true, Sign::NonNegative);
      number(*shape, "radius", where, true, Sign::NonNegative);
    } else if (type == "mesh") {
      if (!shape->Attribute("filename")) refuse(*shape, where, "<mesh> has no filename attribute");
      vector3(*shape, "scale", where, false);
    } else {
      refuse(*shape, where, "<" + type + "> is not a shape urdfdom reads (box, cylinder, sphere or mesh)");
    }
  }
  counts[name] = collisions;
}

struct JointEdge {
  std::string name, parent, child;
  int line;
};

// A <joint>'s origin, axis and limits, and its place in the tree.
void check_joint(const TiXmlElement& joint, std::vector<JointEdge>& edges) {
  const char* name = joint.Attribute("name");
  if (!name) refuse(joint, "a <joint>", "it has no name attribute");
  const std::string owner = "joint " + in_quotes(name);
  origin(joint, owner);
  if (const TiXmlElement* axis = joint.FirstChildElement("axis")) vector3(*axis, "xyz", owner, false);
  const TiXmlElement* limit = joint.FirstChildElement("limit");
  if (limit)
    for (const char* a : {"lower", "upper", "effort", "velocity"}) number(*limit, a, owner, false);
  // urdfdom refuses these without a word graspopt can pass on: say it here.
  const char* type = joint.Attribute("type");
  if (!limit && type && (std::string(type) == "revolute" || std::string(type) == "prismatic"))
    refuse(joint, owner, "is " + std::string(type) + " and has no <limit>: the URDF requires <limit lower upper effort "
                         "velocity> for it (m for a prismatic joint)");
  auto link_of = [&](const char* element) {
    const TiXmlElement* e = joint.FirstChildElement(element);
    const char* l = e ? e->Attribute("link") : nullptr;
    return std::string(l ? l : "");
  };
  edges.push_back(JointEdge{name, link_of("parent"), link_of("child"), joint.Row()});
}

// No self-loop, no link with two parents, no cycle, no chain longer than kMaxUrdfChainJoints.
void check_tree(const std::vector<JointEdge>& edges) {
  std::map<std::string, const JointEdge*> parent_of;  // child link -> its joint
  for (const JointEdge& j : edges) {
    if (j.parent.empty() || j.child.empty()) continue;  // urdfdom refuses it, naming the joint
    const Where where{j.line, "joint " + in_quotes(j.name)};
    if (j.parent == j.child)
      throw UrdfTextError(where.message("link " + in_quotes(j.child) + " is both its parent and its child"));
    const auto [it, inserted] = parent_of.emplace(j.child, &j);
    if (!inserted)
      throw UrdfTextError(where.message("link " + in_quotes(j.child) + " is already the child of joint " +
                                        in_quotes(it->second->name) + ": in a URDF each link has one parent"));
  }
  constexpr int kFollowing = -1;
  std::map<std::string, int> depth;  // joints between a link and its tree's root
  for (const auto& start : parent_of) {
    if (depth.count(start.first)) continue;
    std::vector<const std::string*> path;  // links whose depth waits for their parent's
    const std::string* link = &start.first;
    int base = 0;
    for (;;) {
      const auto known = depth.find(*link);
      if (known != depth.end()) {
        if (known->second != kFollowing) {
          base = known->second;
          break;
        }
        // A cycle: the joints from `link` round to it.
        std::string joints;
        const auto first = std::find_if(path.begin(), path.end(), [&](const std::string* l) { return *l == *link; });
        for (auto l = first; l != path.end(); ++l) joints += (joints.empty() ? "" : ", ") + in_quotes(parent_of.at(**l)->name);
        throw UrdfTextError("line " + std::to_string(parent_of.at(**first)->line) + ": joints " + joints +
                            " form a cycle (link " + in_quotes(*link) + " is its own ancestor): a URDF is a tree");
      }
      const auto up = parent_of.find(*link);
      if (up == parent_of.end()) {  // a root
        depth[*link] = 0;
        break;
      }
      depth[*link] = kFollowing;
      path.push_back(link);
      link = &up->second->parent;
    }
    for (auto l = path.rbegin(); l != path.rend(); ++l) {
      depth[**l] = ++base;
      if (base > kMaxUrdfChainJoints) {
        const JointEdge& j = *parent_of.at(**l);
        throw UrdfTextError(Where{j.line, "joint " + in_quotes(j.name)}.message(
            "its child link " + in_quotes(**l) + " is more than " + std::to_string(kMaxUrdfChainJoints) +
            " joints below the root of its tree: chains that long are refused"));
      }
    }
  }
}

}  // namespace

XmlScan scan_xml(std::string_view text, const XmlLimits& limits) { return Scanner(text, limits).run(); }

UrdfLinkCounts check_urdf_text(const std::string& text) {
  scan_xml(text, XmlLimits{kMaxUrdfDepth, kMaxUrdfNodes, kMaxUrdfAttributes});
  UrdfLinkCounts counts;
  std::vector<JointEdge> edges;
  {
    TiXmlDocument doc;
    doc.Parse(text.c_str());
    if (doc.Error())
      throw UrdfTextError((doc.ErrorRow() > 0 ? "line " + std::to_string(doc.ErrorRow()) + ", column " +
                                                    std::to_string(doc.ErrorCol()) + ": "
                                              : std::string()) +
                          "not a valid URDF: not well-formed XML (TinyXML: " + doc.ErrorDesc() + ")");
    const TiXmlElement* robot = doc.FirstChildElement("robot");
    if (!robot) throw UrdfTextError("not a valid URDF: it has no <robot> element");
    for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link"))
      check_link(*l, counts);
    for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"))
      check_joint(*j, edges);
  }
  check_tree(edges);
  return counts;
}

void check_urdf_model(const UrdfLinkCounts& counts, const urdf::ModelInterface& model) {
  for (const auto& [name, collisions] : counts) {
    const urdf::LinkConstSharedPtr link = model.getLink(name);
    if (link && link->collision_array.size() != collisions)
      throw UrdfTextError("link " + in_quotes(name) + ": urdfdom could not read one of its <visual> or <collision> elements " +
                          "(its message is on stderr) and kept " + std::to_string(link->collision_array.size()) +
                          " of its " + std::to_string(collisions) + " <collision> shapes");
  }
}

}  // namespace graspopt::internal
