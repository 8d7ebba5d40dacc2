// What graspopt checks in a URDF's text before and after urdfdom reads it
// (docs/decisions.md, "URDF limits"). urdfdom parses with TinyXML
// 2.6, which recurses once per nested element (a file nested 60,000 deep
// overflowed the stack), compares each attribute with every earlier one of
// its element (40,000 attributes took 32 s), keeps about 220 bytes per node,
// and steps past the end of the text when it ends inside a UTF-8 character
// (once a byte-order mark or the declaration selects UTF-8); and urdfdom drops
// what it cannot read in a <link> without saying so (a <mass value="nan"/>
// loads as mass 0, a bad <collision> takes the link's other shapes with it),
// and takes joints that form cycles, which graspopt then followed forever.
#pragma once

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>

namespace urdf {
class ModelInterface;
}

namespace graspopt::internal {

/// A problem with the URDF's text; the message names the line and what the
/// file says (a link, a joint, an attribute), not the file (the caller does).
class UrdfTextError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The limits of scan_xml.
struct XmlLimits {
  int depth;               ///< elements open at once, the one being read included
  std::size_t nodes;       ///< elements, attributes, texts, comments and other nodes
  int attributes;          ///< on one element
};

/// What scan_xml saw: the most of each, up to where TinyXML stops.
struct XmlScan {
  int depth = 0;
  std::size_t nodes = 0;
  int attributes = 0;
};

/// \brief One linear pass over `text` that follows TinyXML 2.6.2's parser
/// step by step (its element, attribute, text, comment, CDATA, declaration and
/// "unknown" rules, entities, and its UTF-8 stepping once a byte-order mark or
/// declaration selects UTF-8) without building anything, so that the depth it
/// finds is the depth TinyXML's recursion would reach. Stops where TinyXML
/// would stop with an error.
/// \throws UrdfTextError beyond a limit, or where TinyXML would step past the
///   end of the text (a UTF-8 lead byte cut off by the end, in UTF-8 mode).
XmlScan scan_xml(std::string_view text, const XmlLimits& limits);

/// Per link, what its XML holds that urdfdom might drop: the number of its
/// <collision> elements.
using UrdfLinkCounts = std::map<std::string, std::size_t>;

/// \brief Everything before urdfdom: scan_xml with the URDF limits
/// (urdf_hand.hpp), TinyXML's own parse, every number graspopt uses (each
/// link's <inertial> and <collision> geometry and origins, each joint's
/// origin, axis and limits: finite, masses and sizes not negative), and the
/// joints' tree (no joint from a link to itself, no link the child of two
/// joints, no cycle, no chain longer than kMaxUrdfChainJoints).
/// \throws UrdfTextError naming the line, the link or joint and the attribute.
UrdfLinkCounts check_urdf_text(const std::string& text);

/// \brief After urdfdom: every link kept all its <collision> elements (it drops
/// them all when it cannot read one of them or a <visual> before them).
/// \throws UrdfTextError naming the link.
void check_urdf_model(const UrdfLinkCounts& counts, const urdf::ModelInterface& model);

}  // namespace graspopt::internal
