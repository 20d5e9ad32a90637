// The page assembly of viewer_page.h: escaping, base64 (RFC 4648 vectors), placeholders.
#include "graspq/scene/viewer_page.h"

#include <gtest/gtest.h>

#include "graspq/common/error.h"

namespace graspq::scene {
namespace {

TEST(ViewerPage, Base64MatchesTheRfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(ViewerPage, HtmlEscapeReplacesTheFiveSpecialCharacters) {
  EXPECT_EQ(HtmlEscape("<script>alert('1') & \"x\"</script>"),
            "&lt;script&gt;alert(&#39;1&#39;) &amp; &quot;x&quot;&lt;/script&gt;");
}

TEST(ViewerPage, JsonForScriptCannotCloseTheScriptElementAndParsesBack) {
  const nlohmann::json v = {{"link", "</script><script>alert(1)</script>"}, {"a&b", "<!--"}};
  const std::string text = JsonForScript(v);
  EXPECT_EQ(text.find('<'), std::string::npos);
  EXPECT_EQ(text.find('>'), std::string::npos);
  EXPECT_EQ(text.find('&'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(text), v);
}

TEST(ViewerPage, PageEmbedsTheSceneAndEscapesTheTitle) {
  if (!ViewerAvailable()) {
    EXPECT_THROW(ViewerPage("glb", {}), InputError);
    GTEST_SKIP() << "built without the viewer (viewer/node_modules)";
  }
  ViewerPageInput in;
  in.title = "<script>alert(1)</script>";
  in.source = "@GRASPQ_DATA@";
  const std::string page = ViewerPage("glTF-bytes", in);
  EXPECT_EQ(page.find("<script>alert(1)"), std::string::npos);
  EXPECT_NE(page.find("<title>&lt;script&gt;alert(1)&lt;/script&gt;</title>"), std::string::npos);
  EXPECT_NE(page.find(Base64("glTF-bytes")), std::string::npos);
  EXPECT_EQ(page.find("@GRASPQ_TITLE@"), std::string::npos);
  EXPECT_NE(page.find("Content-Security-Policy"), std::string::npos);
  EXPECT_EQ(page.find("https://cdn"), std::string::npos);
  EXPECT_FALSE(ViewerThreeVersion().empty());
}

}  // namespace
}  // namespace graspq::scene
