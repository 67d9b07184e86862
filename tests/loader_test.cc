// Loading plugins through the C ABI and every way a plugin can fail.
#include "attachments/loader.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace betty::attachments {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const PluginError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::vector<std::string> kObjects = {"zero", "one", "two", "three", "four"};

TEST(Loader, LoadsAndCallsAPluginWrittenWithTheWrapper) {
  auto lib = LoadedPlugin::open(COUNTER_PLUGIN);
  EXPECT_EQ(lib->name(), "counter");
  EXPECT_TRUE(lib->deterministic());
  EXPECT_EQ(lib->predicate_index("at-least"), 0);
  EXPECT_EQ(lib->predicate_index("nope"), -1);
  EXPECT_EQ(lib->effect_index("step"), 0);
  PluginInstance counter(*lib, {{"start", "2"}, {"forbid", "4"}}, kObjects);
  std::string w0 = counter.initial_world();
  EXPECT_EQ(w0, "2");
  EXPECT_TRUE(counter.predicate(0, {2}, w0));   // 2 >= index of "two"
  EXPECT_FALSE(counter.predicate(0, {3}, w0));  // 2 <  index of "three"
  auto next = counter.effect(0, {}, w0);
  ASSERT_EQ(next.size(), 2u);
  EXPECT_EQ(next[0].world, "3");
  EXPECT_EQ(next[0].cost, 1);
  EXPECT_EQ(next[1].world, "4");
  EXPECT_EQ(next[1].cost, 3);
  EXPECT_TRUE(counter.check_transition("go", {}, w0, next[0].world));
  EXPECT_FALSE(counter.check_transition("go", {}, w0, next[1].world));
}

TEST(Loader, ExceptionsInPluginsBecomeErrorsNamingTheCall) {
  auto lib = LoadedPlugin::open(COUNTER_PLUGIN);
  PluginInstance counter(*lib, {}, kObjects);
  std::string msg = error_of([&] { counter.predicate(1, {}, "0"); });
  EXPECT_NE(msg.find("plugin 'counter'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("predicate (explode): boom"), std::string::npos) << msg;
  msg = error_of([&] { counter.predicate(0, {1, 2}, "0"); });
  EXPECT_NE(msg.find("needs 1 arguments"), std::string::npos) << msg;
  msg = error_of([&] { PluginInstance bad(*lib, {{"start", "-1"}}, kObjects); });
  EXPECT_NE(msg.find("failed to start: option start must not be negative"), std::string::npos)
      << msg;
  msg = error_of([&] { PluginInstance bad(*lib, {{"start", "x"}}, kObjects); });
  EXPECT_NE(msg.find("failed to start"), std::string::npos) << msg;
}

TEST(Loader, BrokenPluginsAreRefusedWithClearMessages) {
  EXPECT_NE(error_of([] { LoadedPlugin::open("/nonexistent/libx.so"); }).find("does not exist"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              LoadedPlugin::open(BROKEN_PLUGIN_0);
            }).find("no entry point betty_plugin_entry_v1"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              LoadedPlugin::open(BROKEN_PLUGIN_1);
            }).find("ABI version 99, betty reads versions 1 to 7"),
            std::string::npos);
  EXPECT_NE(error_of([] { LoadedPlugin::open(BROKEN_PLUGIN_2); }).find("returned no plugin info"),
            std::string::npos);
  EXPECT_NE(
      error_of([] { LoadedPlugin::open(BROKEN_PLUGIN_5); }).find("predicate 'p' is declared twice"),
      std::string::npos);
  // Relaxed forms (ABI version 3): declared without the function, or an influence whose argument
  // map points past the effect's arguments.
  EXPECT_NE(error_of([] {
              LoadedPlugin::open(BROKEN_PLUGIN_6);
            }).find("declares BETTY_CAP_RELAXED but no relaxed function"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              LoadedPlugin::open(BROKEN_PLUGIN_7);
            }).find("influence #0 maps argument 0 of 'p' to 1, not an argument of effect 'e'"),
            std::string::npos);
  // A file that is not a shared library at all.
  std::string text = (std::filesystem::temp_directory_path() / "betty_not_a_plugin.so").string();
  FILE* f = std::fopen(text.c_str(), "w");
  std::fputs("hello", f);
  std::fclose(f);
  EXPECT_NE(error_of([&] { LoadedPlugin::open(text); }).find("cannot load plugin"),
            std::string::npos);

  auto refuse = LoadedPlugin::open(BROKEN_PLUGIN_4);
  EXPECT_NE(error_of([&] {
              PluginInstance p(*refuse, {}, {});
            }).find("failed to start: no world file given"),
            std::string::npos);
}

TEST(Loader, GarbageAnswersAreErrors) {
  auto lib = LoadedPlugin::open(BROKEN_PLUGIN_3);
  PluginInstance p(*lib, {}, {});
  EXPECT_NE(error_of([&] { p.initial_world(); }).find("gave 0 initial worlds"), std::string::npos);
  EXPECT_NE(error_of([&] { p.predicate(0, {}, ""); }).find("with 7, not 0 or 1"),
            std::string::npos);
  EXPECT_NE(error_of([&] { p.effect(0, {}, "w"); }).find("costs must be between 0 and 2^40"),
            std::string::npos);
  EXPECT_TRUE(p.check_transition("go", {}, "a", "b"));  // no check function: accepted
}

TEST(Loader, FindsPluginsByNameInThePluginPath) {
  std::string dir = std::filesystem::path(COUNTER_PLUGIN).parent_path().string();
  EXPECT_EQ(find_plugin("counter_plugin", {"/nonexistent", dir}), COUNTER_PLUGIN);
  EXPECT_EQ(find_plugin(COUNTER_PLUGIN, {}), COUNTER_PLUGIN);
  std::string msg = error_of([&] { find_plugin("grid", {"/nonexistent"}); });
  EXPECT_NE(msg.find("no plugin named 'grid'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("/nonexistent/libgrid.so"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { find_plugin("grid", {}); }).find("set BETTY_PLUGIN_PATH"),
            std::string::npos);
  setenv("BETTY_PLUGIN_PATH", ("/a:" + dir + "::").c_str(), 1);
  EXPECT_EQ(plugin_path_from_environment(), (std::vector<std::string>{"/a", dir}));
  unsetenv("BETTY_PLUGIN_PATH");
}

}  // namespace
}  // namespace betty::attachments
