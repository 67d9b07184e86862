#include "tools/common.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "attachments/plugin_world.h"

namespace betty::cli {

void print_warnings(const pddl::Domain& d, const pddl::Problem* p) {
  for (const auto& w : d.warnings) std::cerr << w.to_string() << "\n";
  if (p) {
    for (const auto& w : p->warnings) std::cerr << w.to_string() << "\n";
  }
}

std::vector<std::string> default_plugin_dirs() {
  std::vector<std::string> dirs;
  char buf[4096];
  ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return dirs;
  std::filesystem::path exe_dir = std::filesystem::path(std::string(buf, n)).parent_path();
  for (const std::string& d : attachments::split_path(BETTY_PLUGIN_DIRS_FROM_EXE)) {
    std::error_code ec;
    std::filesystem::path p = std::filesystem::weakly_canonical(exe_dir / d, ec);
    if (!ec && std::filesystem::is_directory(p, ec)) dirs.push_back(p.string());
  }
  return dirs;
}

// One value per occurrence, repeatable: "--plugin a.so --plugin b.so d.pddl p.pddl" must not
// swallow the positional arguments.
CLI::Option* repeatable(CLI::Option* option) {
  return option->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void add_plugin_options(CLI::App* command, PluginOptions& o) {
  repeatable(command->add_option("--plugin", o.files,
                                 "Plugin file for a domain with semantic attachments (repeatable); "
                                 "plugins not given are looked up by name in the plugin path"));
  repeatable(command->add_option(
      "--plugin-path", o.dirs,
      "Directory to search for plugins by name, before BETTY_PLUGIN_PATH (repeatable)"));
  repeatable(command->add_option("--plugin-option", o.options,
                                 "NAME:KEY=VALUE, an option for plugin NAME (repeatable)"));
  command->add_option("--world", o.world, "World file, given to every plugin as option world");
  command->add_flag("--stats", o.stats,
                    "Print plugin statistics: calls, cache hits and time per predicate and effect");
}

bool parse_plugin_option(const std::string& opt, std::string& name, std::string& key,
                         std::string& value) {
  size_t colon = opt.find(':'), eq = opt.find('=');
  if (colon == std::string::npos || colon == 0 || eq == std::string::npos || eq < colon + 2)
    return false;
  name = opt.substr(0, colon);
  key = opt.substr(colon + 1, eq - colon - 1);
  value = opt.substr(eq + 1);
  return true;
}

void check_world_file(const std::string& world) {
  std::error_code ec;
  if (std::filesystem::is_directory(world, ec))
    throw pddl::InputError(world, {}, "cannot read the world file: it is a directory");
  std::ifstream in(world);
  if (!in) throw pddl::InputError(world, {}, "cannot read the world file");
}

std::unique_ptr<attachments::PluginWorld> make_world(const pddl::Domain& d, const pddl::Problem& p,
                                                     const PluginOptions& o,
                                                     std::string& usage_error) {
  if (!d.has_attachments()) {
    for (const std::string& f : o.files) {
      std::cerr << "warning: the domain has no semantic attachments; plugin " << f
                << " is not used\n";
    }
    if (!o.world.empty()) {
      std::cerr << "warning: the domain has no semantic attachments; --world " << o.world
                << " is not used\n";
    }
    for (const std::string& opt : o.options) {
      std::cerr << "warning: the domain has no semantic attachments; --plugin-option " << opt
                << " is not used\n";
    }
    return nullptr;
  }
  attachments::PluginWorld::Config config;
  config.plugin_files = o.files;
  config.search_path = o.dirs;
  for (const std::string& dir : attachments::plugin_path_from_environment())
    config.search_path.push_back(dir);
  for (const std::string& dir : default_plugin_dirs()) config.search_path.push_back(dir);
  for (const std::string& opt : o.options) {
    std::string name, key, value;
    if (!parse_plugin_option(opt, name, key, value)) {
      usage_error = "--plugin-option takes NAME:KEY=VALUE, not '" + opt + "'";
      return nullptr;
    }
    bool used = false;
    std::string names;
    for (const pddl::PluginRef& ref : d.plugins) {
      used = used || ref.name == name;
      names += (names.empty() ? "'" : ", '") + ref.name + "'";
    }
    if (!used) {
      usage_error = "--plugin-option " + opt + ": the domain uses no plugin '" + name +
                    "' (it uses " + names + ")";
      return nullptr;
    }
    config.options[name].emplace_back(key, value);
  }
  if (!o.world.empty()) {
    check_world_file(o.world);
    config.common_options.emplace_back("world", o.world);
  }
  auto world = std::make_unique<attachments::PluginWorld>(d, p, config);
  for (const std::string& u : world->unused_plugins()) {
    std::cerr << "warning: " << u << " is not used by the domain\n";
  }
  return world;
}

}  // namespace betty::cli
