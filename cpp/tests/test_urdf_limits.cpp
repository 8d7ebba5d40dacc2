// The URDF text checks of issue 24 (cpp/src/urdf_checks.*): the scan that
// bounds TinyXML's recursion must find at least the depth TinyXML itself
// reaches, on texts made of the pieces where the two could disagree
// (comments, CDATA, declarations, processing instructions, quoted '>',
// entities that swallow text, UTF-8 lead bytes that swallow a '<' once a
// declaration selects UTF-8), generated at random and compared with
// TinyXML's own tree; and it refuses what it should.
#include "graspopt/urdf_hand.hpp"
#include "urdf_checks.hpp"

#include <gtest/gtest.h>
#include <tinyxml.h>

#include <algorithm>
#include <random>
#include <string>
#include <utility>
#include <vector>

using graspopt::internal::scan_xml;
using graspopt::internal::UrdfTextError;
using graspopt::internal::XmlLimits;

namespace {

constexpr XmlLimits kNoLimits{1 << 30, std::size_t{1} << 40, 1 << 30};

// The deepest element of TinyXML's tree (kept even when it stops with an error: each node is
// linked once its parse returns, so every element it started is there).
int tinyxml_depth(const std::string& text, bool& error) {
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  error = doc.Error();
  int deepest = 0;
  std::vector<std::pair<const TiXmlNode*, int>> todo{{&doc, 0}};
  while (!todo.empty()) {
    const auto [node, depth] = todo.back();
    todo.pop_back();
    deepest = std::max(deepest, depth);
    for (const TiXmlNode* c = node->FirstChild(); c; c = c->NextSibling())
      todo.emplace_back(c, depth + (c->ToElement() ? 1 : 0));
  }
  return deepest;
}

const std::vector<std::string>& pieces() {
  static const std::vector<std::string> p{
      "<a>", "</a>", "<a>", "</a>", "<b>", "</b>", "<a/>", "<a x='1'>", "<a x=\"1\"/>", "<a x='>'>", "<a x=\"<a>\">",
      "<a x=1>", "<a x='1' x='2'>", "< a>", "<_a>", "</_a>", "</a >", "<a\t>", "<a/ >", "<!-- <a> -->", "<!-- </a> -->",
      "<!---->", "<![CDATA[<a>]]>", "<![CDATA[</a>]]>", "<?xml version='1.0'?>", "<?xml version='1.0' encoding='UTF-8'?>",
      "<?XML encoding='latin1'?>", "<?xml encoding=\"&#85;TF-8\"?>", "<?xml foo='>' ?>", "<?pi <a> ?>", "<?pi ?>",
      "<!DOCTYPE r [<!ENTITY e 'v'>]>", "<!x>", "&#x<a>x;", "&#x</a>x;", "&#<a>#1;", "&#12;", "&#x4a;", "&amp;", "&lt;",
      "&", "#", "x;", ";", "\xEF\xBB\xBF", "\xEF\xBF\xBE", "\xE0", "\xC3", "\xF0", "\xC3\xA9", "\xE2\x82\xAC", "\x80",
      "<\x80>", "</\x80>", "<a\xEF\xBB\xBF>", "'", "\"", "<", ">", "/", "=", " ", "\n", "text", "-->", "]]>", "?>"};
  return p;
}

}  // namespace

TEST(UrdfLimits, ScanFindsTinyXmlsDepth) {
  std::mt19937 rng(24u);
  int compared = 0, valid = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::string text = trial % 3 == 0 ? "" : (trial % 3 == 1 ? "\xEF\xBB\xBF" : "<?xml version='1.0' encoding='UTF-8'?>");
    const int n = std::uniform_int_distribution<int>(1, 40)(rng);
    for (int k = 0; k < n; ++k)
      text += pieces()[std::uniform_int_distribution<size_t>(0, pieces().size() - 1)(rng)];
    graspopt::internal::XmlScan scan;
    try {
      scan = scan_xml(text, kNoLimits);
    } catch (const UrdfTextError&) {
      continue;  // TinyXML would read past the end of this text: it is never given it
    }
    bool error = false;
    const int depth = tinyxml_depth(text, error);
    ASSERT_GE(scan.depth, depth) << "text: " << text;
    if (!error) {
      ASSERT_EQ(scan.depth, depth) << "text: " << text;
      ++valid;
    }
    ++compared;
  }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(valid, 100);
}

TEST(UrdfLimits, ScanFollowsWhatTinyXmlSwallows) {
  // Once UTF-8 is selected a lead byte takes the next two bytes, "</" included: TinyXML then
  // never closes <a>, and the next <a> nests. A byte-by-byte scan would see depth 2.
  std::string text = "<?xml version='1.0' encoding='UTF-8'?><r>";
  for (int k = 0; k < 10; ++k) text += "<a>\xE0</a>";
  bool error = false;
  EXPECT_EQ(tinyxml_depth(text, error), 11);
  EXPECT_EQ(scan_xml(text, kNoLimits).depth, 11);
  // Without the declaration the same bytes are one byte each.
  EXPECT_EQ(scan_xml(text.substr(text.find("<r>")), kNoLimits).depth, 2);
  // A numeric entity runs to the first ';' whatever lies between (only the digits after its last 'x' count).
  text = "<r>";
  for (int k = 0; k < 10; ++k) text += "<a>&#x</a>x;";
  EXPECT_EQ(tinyxml_depth(text, error), 11);
  EXPECT_EQ(scan_xml(text, kNoLimits).depth, 11);
}

TEST(UrdfLimits, ScanRefusesATextTinyXmlWouldStepPastTheEndOf) {
  // In UTF-8 mode a lead byte at the end takes bytes beyond the terminating NUL.
  try {
    scan_xml("<?xml version='1.0' encoding='UTF-8'?>\n<r>\xE0", kNoLimits);
    ADD_FAILURE() << "no error";
  } catch (const UrdfTextError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  // Unclosed comments, CDATA sections and quoted values are TinyXML's own errors: the scan stops there.
  for (const std::string text : {"<r><!-- <a><a>", "<r><![CDATA[ <a><a>", "<r a='<a><a>", "<r><a b=\"<a><a>"}) {
    bool error = false;
    EXPECT_EQ(scan_xml(text, kNoLimits).depth, tinyxml_depth(text, error)) << text;
    EXPECT_TRUE(error) << text;
  }
}

TEST(UrdfLimits, ScanStopsAtEachLimit) {
  const XmlLimits limits{4, 50, 3};
  EXPECT_EQ(scan_xml("<a><b><c><d/></c></b></a>", limits).depth, 4);
  EXPECT_THROW(scan_xml("<a><b><c><d><e/></d></c></b></a>", limits), UrdfTextError);
  EXPECT_EQ(scan_xml("<a x='1' y='2' z='3'/>", limits).attributes, 3);
  EXPECT_THROW(scan_xml("<a x='1' y='2' z='3' w='4'/>", limits), UrdfTextError);
  std::string wide = "<a>";
  for (int k = 0; k < 60; ++k) wide += "<b/>";
  EXPECT_THROW(scan_xml(wide + "</a>", limits), UrdfTextError);
  // Comments, CDATA and quoted values hold no elements; "/>" closes.
  EXPECT_EQ(scan_xml("<a><!-- <b><c><d><e> --><![CDATA[<b><c><d><e>]]><b x='<c><d><e>'/></a>", limits).depth, 2);
}

TEST(UrdfLimits, DeepTextIsRefusedBeforeUrdfdom) {
  // 200,000 nested elements overflowed TinyXML's stack (SIGSEGV).
  const int n = 200000;
  std::string text = "<robot name='r'>";
  for (int k = 0; k < n; ++k) text += "<a>";
  for (int k = 0; k < n; ++k) text += "</a>";
  text += "</robot>";
  try {
    graspopt::urdf_fingers_from_string(text, "palm", {"tip"});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nested deeper than 64"), std::string::npos) << e.what();
  }
}
