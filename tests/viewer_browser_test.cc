// The 3-D viewer in a real browser: headless Chromium (Debian's chromium-headless-shell or
// chromium; scripts/setup.sh installs one) loads viewer.html of the one-stick plan from disk at
// the first and the last step, with WebGL on SwiftShader. The page must report no console error,
// uncaught exception or WebGL error; the screenshots must not be blank, and must differ where the
// plan moved something (the meat, carried to the crow) and not where nothing moved. Skipped, with
// a message that says so, where no Chromium is installed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <octomap/octomap.h>
#include <png.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "render/base64.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kBetty = BETTY_BINARY;
const std::string kSource = BETTY_SOURCE_DIR;

// BETTY_CHROMIUM, else the first of chromium-headless-shell and chromium on PATH.
std::string find_chromium() {
  if (const char* c = std::getenv("BETTY_CHROMIUM"); c && *c) return c;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::vector<std::string> all;
  for (std::string d; std::getline(dirs, d, ':');) all.push_back(d.empty() ? "." : d);
  for (const char* name : {"chromium-headless-shell", "chromium"})
    for (const std::string& d : all)
      if (::access((fs::path(d) / name).c_str(), X_OK) == 0) return (fs::path(d) / name).string();
  return "";
}

// Runs argv with stdout and stderr into files; kills it after `seconds`. Returns the exit code
// (or -1 when it had to be killed).
int run(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err,
        int seconds) {
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);  // its own group, to end it whole
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid;
  int rc = posix_spawnp(&pid, args[0], &files, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) return -2;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  const uint8_t* at(int x, int y) const { return &rgb[(size_t(y) * width + x) * 3]; }
};

Image read_png(const fs::path& file) {
  Image img;
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, file.c_str())) return img;
  png.format = PNG_FORMAT_RGB;
  img.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, img.rgb.data(), 0, nullptr)) return {};
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  return img;
}

bool differ(const uint8_t* a, const uint8_t* b, int by = 24) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > by;
}

// The fraction of pixels that differ within [x0, x1) x [y0, y1).
double changed(const Image& a, const Image& b, int x0, int y0, int x1, int y1) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min({x1, a.width, b.width});
  y1 = std::min({y1, a.height, b.height});
  size_t n = 0, total = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x, ++total) n += differ(a.at(x, y), b.at(x, y));
  return total ? double(n) / total : 0;
}

struct Shot {
  json report;
  Image image;
  std::string log;
};

class ViewerInBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    chromium_ = find_chromium();
    if (chromium_.empty()) return;
    // One directory per process: ctest runs the tests of this suite in parallel processes.
    dir_ = fs::temp_directory_path() / ("betty_browser_test." + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::string cmd = kBetty + " plan " + kSource + "/domains/betty/domain.pddl " + kSource +
                      "/problems/betty/one-stick.pddl --world " + kSource +
                      "/problems/betty/one-stick.yaml --quiet --plan-file " +
                      (dir_ / "plan").string() + " --world-plan " + (dir_ / "plan.json").string() +
                      " --render " + (dir_ / "pictures").string() + " > " +
                      (dir_ / "plan.out").string() + " 2>&1";
    planned_ = std::system(cmd.c_str()) == 0;
  }

  // What the browser saw stays for a look when a test failed.
  static void TearDownTestSuite() {
    const ::testing::TestSuite* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    std::error_code ec;
    if (!dir_.empty() && suite && suite->Passed()) fs::remove_all(dir_, ec);
  }

  void SetUp() override {
    if (chromium_.empty())
      GTEST_SKIP() << "Chromium is not installed (Debian: chromium-headless-shell or chromium; "
                      "scripts/setup.sh installs it): the viewer is not tested in a browser";
    ASSERT_TRUE(planned_) << read(dir_ / "plan.out");
  }

  // Loads the viewer at `hash`, dumps its DOM and takes a screenshot, in one run.
  static Shot load(const std::string& hash,
                   const fs::path& page = dir_ / "pictures" / "viewer.html") {
    Shot s;
    std::string tag = page.parent_path().filename().string() + "-" + hash;
    fs::path png = dir_ / ("shot-" + tag + ".png");
    fs::path profile = dir_ / ("profile-" + tag);
    std::vector<std::string> argv = {chromium_};
    if (fs::path(chromium_).filename() == "chromium") argv.push_back("--headless");
    for (const char* a :
         {"--no-sandbox", "--no-first-run", "--hide-scrollbars", "--use-angle=swiftshader",
          "--enable-unsafe-swiftshader", "--enable-logging=stderr", "--window-size=1200,800",
          "--virtual-time-budget=3000", "--dump-dom"})
      argv.push_back(a);
    argv.push_back("--user-data-dir=" + profile.string());
    argv.push_back("--screenshot=" + png.string());
    argv.push_back("file://" + page.string() + "#step=" + hash);
    fs::path out = dir_ / ("dom-" + tag + ".html"), err = dir_ / ("log-" + tag + ".txt");
    int rc = run(argv, out, err, 120);
    s.log = read(err);
    EXPECT_EQ(rc, 0) << "chromium exited with " << rc << "\n" << s.log;
    std::string dom = read(out);
    size_t a = dom.find("<pre id=\"report\"");
    if (a == std::string::npos) {
      ADD_FAILURE() << "no report in the page: " << dom.substr(0, 2000) << "\n" << s.log;
      return s;
    }
    a = dom.find('>', a) + 1;
    std::string text = dom.substr(a, dom.find("</pre>", a) - a);
    for (auto [from, to] :
         {std::pair{"&quot;", "\""}, {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
      for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + 1))
        text.replace(at, std::string(from).size(), to);
    }
    s.report = json::parse(text, nullptr, false);
    EXPECT_FALSE(s.report.is_discarded()) << text;
    s.image = read_png(png);
    EXPECT_GT(s.image.width, 0) << "no screenshot " << png;
    return s;
  }

  static std::string chromium_;
  static fs::path dir_;
  static bool planned_;
};
std::string ViewerInBrowser::chromium_;
fs::path ViewerInBrowser::dir_;
bool ViewerInBrowser::planned_ = false;

TEST_F(ViewerInBrowser, FirstAndLastStepShowTheSceneAndWhatMoved) {
  // The two loads at once (each waits for its virtual time budget).
  std::future<Shot> later = std::async(std::launch::async, [] { return load("last"); });
  Shot first = load("0"), last = later.get();
  for (const Shot* s : {&first, &last}) {
    EXPECT_EQ(s->report.value("status", std::string("none")), "ok") << s->report.dump();
    EXPECT_TRUE(s->report["errors"].empty()) << s->report.dump();
    // Uncaught exceptions also reach Chromium's log.
    EXPECT_EQ(s->log.find("Uncaught"), std::string::npos) << s->log;
    // Not blank: the page's own count of the canvas, and the screenshot's.
    EXPECT_GT(s->report.value("nonblank", 0.0), 0.05) << s->report.dump();
  }
  const size_t steps = json::parse(read(dir_ / "plan.json"))["steps"].size();
  ASSERT_EQ(first.report["step"], 0);
  ASSERT_EQ(last.report["step"], steps);
  EXPECT_NE(first.report["hash"], last.report["hash"]);
  ASSERT_GT(first.image.width, 0);
  ASSERT_EQ(first.image.width, last.image.width);
  const std::vector<double> canvas = first.report["canvas"];
  ASSERT_EQ(canvas.size(), 4u);
  int cw = static_cast<int>(canvas[2]), ch = static_cast<int>(canvas[3]);
  ASSERT_GT(cw, 200);
  const uint8_t background[3] = {0xf4, 0xf6, 0xf8};
  for (const Shot* s : {&first, &last}) {
    size_t drawn = 0;
    for (int y = 0; y < ch; ++y)
      for (int x = 0; x < cw; ++x) drawn += differ(s->image.at(x, y), background);
    EXPECT_GT(double(drawn) / (double(cw) * ch), 0.05) << "the canvas looks blank";
  }
  // Where the meat was at the first step, the pictures differ: it was carried away.
  const std::vector<double> meat = first.report["bodies"]["meat"];
  ASSERT_EQ(meat.size(), 4u);
  double at_meat =
      changed(first.image, last.image, int(meat[0]), int(meat[1]), int(meat[2]), int(meat[3]));
  EXPECT_GT(at_meat, 0.2) << "the meat's place at step 0 looks the same at the last step";
  // The far corner of the table, where nothing moved, is the same in both.
  double corner = changed(first.image, last.image, cw - 120, ch - 120, cw - 20, ch - 20);
  EXPECT_LT(corner, 0.01) << "pixels changed where nothing moved";
}

// A terrain of many heights (eight shades of boxes, each band drawn by its own instanced mesh)
// fills the view: every band is drawn where its boxes are. (three.js r111 drew every band at the
// first band's places when the bands shared one geometry: most of the terrain was missing.)
// An arm's plan (problems/betty/seed-s3-arm): the viewer loads without errors and draws the
// arm's links, moved by the world's link poses: the same plan without them looks otherwise.
TEST_F(ViewerInBrowser, AnArmsLinksAreDrawn) {
  const std::string task = kSource + "/domains/betty/domain.pddl " + kSource +
                           "/problems/betty/seed-s3-arm.pddl --world " + kSource +
                           "/problems/betty/seed-s3-arm.yaml";
  std::string cmd = kBetty + " plan " + task + " --quiet --plan-file " +
                    (dir_ / "arm.plan").string() + " --world-plan " + (dir_ / "arm.json").string() +
                    " > " + (dir_ / "arm.out").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read(dir_ / "arm.out");
  json plan = json::parse(read(dir_ / "arm.json"));
  auto strip = [](json& world) { world["geometry"]["actor"].erase("links"); };
  for (json& step : plan["steps"]) {
    ASSERT_TRUE(step["world"]["geometry"]["actor"].contains("links"));
    strip(step["world"]);
    for (json& w : step["trajectory"]) strip(w);
  }
  strip(plan["final"]);
  std::ofstream(dir_ / "arm-without-links.json") << plan.dump();
  for (const char* name : {"arm", "arm-without-links"}) {
    cmd = kBetty + " render --world-plan " + (dir_ / (std::string(name) + ".json")).string() +
          " --no-png --out " + (dir_ / name).string() + " > " + (dir_ / "render.out").string() +
          " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read(dir_ / "render.out");
  }
  Shot with = load("0", dir_ / "arm" / "viewer.html");
  Shot without = load("0", dir_ / "arm-without-links" / "viewer.html");
  EXPECT_EQ(with.report.value("status", std::string("none")), "ok") << with.report.dump();
  EXPECT_TRUE(with.report["errors"].empty()) << with.report.dump();
  EXPECT_GT(changed(with.image, without.image, 0, 0, 860, 800), 0.02);
}

// Plans tests/data/NAME.pddl in NAME.yaml with --render into dir_/NAME (the pictures) and
// dir_/NAME.json (the world plan).
void plan_test_world(const std::string& name, const fs::path& dir) {
  const std::string data = kSource + "/tests/data/" + name;
  std::string cmd = kBetty + " plan " + kSource + "/domains/betty/domain.pddl " + data +
                    ".pddl --world " + data + ".yaml --quiet --plan-file " +
                    (dir / (name + ".plan")).string() + " --world-plan " +
                    (dir / (name + ".json")).string() + " --render " + (dir / name).string() +
                    " > " + (dir / (name + ".out")).string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read(dir / (name + ".out"));
}

// Pixels within a box of the screenshot that are clearly green (the stick's colour, #2ca02c, as
// lit or as its paler x-ray; nothing else in the scene is green).
size_t green_pixels(const Image& img, const std::vector<double>& box) {
  size_t n = 0;
  for (int y = std::max(0, int(box[1])); y < std::min(img.height, int(box[3])); ++y)
    for (int x = std::max(0, int(box[0])); x < std::min(img.width, int(box[2])); ++x) {
      const uint8_t* p = img.at(x, y);
      n += p[1] > p[0] + 40 && p[1] > p[2] + 40;
    }
  return n;
}

// A stick shut in a closed case (four walls and a lid): with the x-ray off it cannot be seen
// at all; with it on (the default) it shows through the lid.
TEST_F(ViewerInBrowser, ABodyShutInACaseShowsThrough) {
  ASSERT_NO_FATAL_FAILURE(plan_test_world("closed-case", dir_));
  const fs::path page = dir_ / "closed-case" / "viewer.html";
  std::future<Shot> plain = std::async(std::launch::async, [&] { return load("0&noxray", page); });
  Shot xray = load("0", page), off = plain.get();
  for (const Shot* s : {&xray, &off}) {
    EXPECT_EQ(s->report.value("status", std::string("none")), "ok") << s->report.dump();
    ASSERT_GT(s->image.width, 0);
  }
  EXPECT_EQ(xray.report["xray"], true);
  EXPECT_EQ(off.report["xray"], false);
  const std::vector<double> stick = xray.report["bodies"]["stick"];
  ASSERT_EQ(stick.size(), 4u);
  EXPECT_LT(green_pixels(off.image, stick), 20u) << "the stick is to be hidden by its case";
  EXPECT_GT(green_pixels(xray.image, stick), 400u) << "the stick does not show through its case";
}

// Thirty named boxes in one place: the labels shown do not overlap; those with no room are
// hidden.
TEST_F(ViewerInBrowser, LabelsThatWouldOverlapAreHidden) {
  ASSERT_NO_FATAL_FAILURE(plan_test_world("closed-case", dir_));
  json plan = json::parse(read(dir_ / "closed-case.json"));
  json& labels = plan["scene"]["geometry"]["environment"]["labels"];
  for (int i = 0; i < 30; ++i)
    labels.push_back({{"name", "crate-" + std::to_string(i)},
                      {"min", {0.5, 0.1, 0.105}},
                      {"max", {0.52, 0.12, 0.12}}});
  std::ofstream(dir_ / "crates.json") << plan.dump();
  std::string cmd = kBetty + " render --world-plan " + (dir_ / "crates.json").string() +
                    " --no-png --out " + (dir_ / "crates").string() + " > " +
                    (dir_ / "crates.out").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read(dir_ / "crates.out");
  Shot s = load("0", dir_ / "crates" / "viewer.html");
  EXPECT_EQ(s.report.value("status", std::string("none")), "ok") << s.report.dump();
  ASSERT_TRUE(s.report.contains("labels")) << s.report.dump();
  const json& shown = s.report["labels"];
  EXPECT_GT(s.report.value("hiddenLabels", 0), 0);
  EXPECT_EQ(shown.size() + s.report.value("hiddenLabels", 0), 30u + 6 + 2 + 1);
  for (size_t i = 0; i < shown.size(); ++i)
    for (size_t j = i + 1; j < shown.size(); ++j) {
      const json &a = shown[i], &b = shown[j];
      const double e = 0.5;  // CSS px rounding
      EXPECT_FALSE(a[1].get<double>() < b[3].get<double>() - e &&
                   b[1].get<double>() < a[3].get<double>() - e &&
                   a[2].get<double>() < b[4].get<double>() - e &&
                   b[2].get<double>() < a[4].get<double>() - e)
          << a.dump() << " and " << b.dump() << " overlap";
    }
}

TEST_F(ViewerInBrowser, EveryHeightBandOfATerrainIsDrawn) {
  octomap::OcTree tree(0.01);
  for (int x = 0; x < 80; ++x)
    for (int y = 0; y < 80; ++y) {
      int z = 20 + static_cast<int>(std::lround(8 * std::sin(x / 9.0) * std::cos(y / 7.0)));
      tree.updateNode(octomap::OcTreeKey(32768 + x, 32768 + y, 32768 + z), true, true);
    }
  tree.updateInnerOccupancy();
  std::ostringstream bt;
  tree.writeBinary(bt);
  auto world = [](double x) {
    json pose = {{"xyz", {x, 0.4, 0.5}}, {"quat_wxyz", {1, 0, 0, 0}}};
    return json{{"geometry",
                 {{"actor",
                   {{"name", "crow"},
                    {"pose", pose},
                    {"beak_tip", {x + 0.06, 0.4, 0.5}},
                    {"head_radius", 0.02},
                    {"beak_radius", 0.003}}},
                  {"bodies", json::array()}}}};
  };
  json plan = {
      {"domain", "terrain"},
      {"problem", "terrain"},
      {"cost", 1},
      {"scene",
       {{"geometry",
         {{"environment",
           {{"source", "test"},
            {"octree",
             {{"format", "octomap-bt"}, {"base64", betty::render::encode_base64(bt.str())}}}}}}}}},
      {"steps", {{{"action", "(fly crow)"}, {"world", world(0.2)}}}},
      {"final", world(0.6)}};
  std::ofstream(dir_ / "terrain.json") << plan.dump();
  std::string cmd = kBetty + " render --world-plan " + (dir_ / "terrain.json").string() +
                    " --no-png --out " + (dir_ / "terrain").string() + " > " +
                    (dir_ / "terrain.out").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read(dir_ / "terrain.out");
  Shot s = load("0", dir_ / "terrain" / "viewer.html");
  EXPECT_EQ(s.report.value("status", std::string("none")), "ok") << s.report.dump();
  EXPECT_GT(s.report.value("nonblank", 0.0), 0.3) << s.report.dump();
}

}  // namespace
