// Which files the web server serves: names map into the two roots, nothing reaches outside them.
#include "http_files.hpp"

#include <gtest/gtest.h>

namespace imud::daemon {
namespace {

const std::string kWeb = "/srv/web";
const std::string kModules = "/srv/node_modules";

std::string path_of(std::string_view target) {
  const auto f = resolve_static_file(target, kWeb, kModules);
  return f ? f->path : "(none)";
}

TEST(HttpFiles, RootIsTheIndexPage) {
  const auto f = resolve_static_file("/", kWeb, kModules);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->path, "/srv/web/index.html");
  EXPECT_EQ(f->content_type, "text/html; charset=utf-8");
  EXPECT_EQ(path_of("/?reload=1"), "/srv/web/index.html");
}

TEST(HttpFiles, PageFilesComeFromTheWebRoot) {
  EXPECT_EQ(path_of("/app.js"), "/srv/web/app.js");
  EXPECT_EQ(path_of("/style.css?v=2"), "/srv/web/style.css");
  EXPECT_EQ(path_of("/sub/dir/x-1_y.js"), "/srv/web/sub/dir/x-1_y.js");
}

TEST(HttpFiles, OnlyTheLibrariesThePageLoadsComeFromNodeModules) {
  EXPECT_EQ(path_of("/vendor/three/build/three.module.js"), "/srv/node_modules/three/build/three.module.js");
  EXPECT_EQ(path_of("/vendor/three/examples/jsm/controls/OrbitControls.js"),
            "/srv/node_modules/three/examples/jsm/controls/OrbitControls.js");
  EXPECT_EQ(path_of("/vendor/uplot/dist/uPlot.esm.js"), "/srv/node_modules/uplot/dist/uPlot.esm.js");
  EXPECT_EQ(path_of("/vendor/playwright-core/package.json"), "(none)");
  EXPECT_EQ(path_of("/vendor/three/package.json"), "(none)");
  EXPECT_EQ(path_of("/vendor/three/build"), "(none)");
}

TEST(HttpFiles, NothingOutsideTheRoots) {
  for (const char* target : {"/../etc/passwd", "/..", "/a/../../x", "/vendor/three/build/../../../x", "/%2e%2e/x",
                             "/.git/config", "/a/.hidden", "//etc/passwd", "/a//b", "/a\\b", "relative.js", "",
                             "/sp ace.js", "/a/./b.js", "/vendor/uplot/dist/../../../../etc/passwd"})
    EXPECT_EQ(path_of(target), "(none)") << target;
}

TEST(HttpFiles, ContentTypes) {
  EXPECT_EQ(content_type_for("a.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type_for("a.mjs"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type_for("a.css"), "text/css; charset=utf-8");
  EXPECT_EQ(content_type_for("a.json"), "application/json");
  EXPECT_EQ(content_type_for("a.png"), "image/png");
  EXPECT_EQ(content_type_for("a.tar.gz"), "application/octet-stream");
  EXPECT_EQ(content_type_for("js"), "application/octet-stream");
}

}  // namespace
}  // namespace imud::daemon
