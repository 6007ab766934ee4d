// cairn/version.h: the macros agree with each other, the library and package.xml.
#include "cairn/version.h"

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "gtest/gtest.h"

namespace cairn {
namespace {

TEST(VersionTest, StringIsTheParts) {
  EXPECT_EQ(std::string(CAIRN_VERSION), std::to_string(CAIRN_VERSION_MAJOR) + "." +
                                            std::to_string(CAIRN_VERSION_MINOR) + "." +
                                            std::to_string(CAIRN_VERSION_PATCH));
}

TEST(VersionTest, LibraryIsTheHeaders) { EXPECT_STREQ(VersionString(), CAIRN_VERSION); }

// package.xml (ROS) states the version again; it has to follow CMakeLists.txt's.
TEST(VersionTest, PackageXmlAgrees) {
  std::ifstream file(CAIRN_PACKAGE_XML);
  ASSERT_TRUE(file) << "cannot open " << CAIRN_PACKAGE_XML;
  std::stringstream text;
  text << file.rdbuf();
  const std::string xml = text.str();
  std::smatch match;
  ASSERT_TRUE(std::regex_search(xml, match, std::regex("<version>\\s*([^<\\s]*)\\s*</version>")))
      << CAIRN_PACKAGE_XML << " has no <version>";
  EXPECT_EQ(match[1].str(), CAIRN_VERSION) << CAIRN_PACKAGE_XML;
  EXPECT_NE(xml.find("<name>cairn</name>"), std::string::npos);
}

}  // namespace
}  // namespace cairn
