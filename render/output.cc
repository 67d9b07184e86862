#include "render/output.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "render/svg.h"
#include "render/viewer.h"

extern char** environ;

namespace betty::render {

namespace {

namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw RenderOutputError("cannot write " + path.string());
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs argv[0] (found on PATH) without a shell; true if it exited 0.
bool run(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid;
  if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return false;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string storyboard_page(const WorldPlan& plan, const std::vector<Picture>& pictures) {
  std::string title = "betty storyboard: " + plan.problem;
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
                    xml_escape(title) +
                    "</title><style>body{font-family:sans-serif;margin:24px;color:#222}"
                    "figure{margin:0 0 32px 0}img{max-width:100%;border:1px solid #ddd}"
                    "figcaption{font-weight:bold;margin:4px 0}</style></head><body>\n<h1>" +
                    xml_escape(title) + "</h1>\n<p>" + xml_escape(plan.domain) + " &middot; cost " +
                    std::to_string(plan.cost) +
                    " &middot; <a href=\"viewer.html\">3-D viewer</a></p>\n";
  for (const Picture& p : pictures)
    out += "<figure><figcaption>" + xml_escape(p.caption) + "</figcaption><img src=\"" + p.file +
           "\" alt=\"" + xml_escape(p.caption) + "\"></figure>\n";
  return out + "</body></html>\n";
}

}  // namespace

std::string find_png_converter() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (size_t start = 0; start <= dirs.size();) {
    size_t colon = dirs.find(':', start);
    std::string dir =
        dirs.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    fs::path candidate = fs::path(dir.empty() ? "." : dir) / "rsvg-convert";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return "";
}

RenderReport render_to_directory(const WorldPlan& plan, const std::string& dir,
                                 const RenderOptions& o) {
  RenderReport r;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) throw RenderOutputError("cannot make the directory " + dir);
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Picture> pictures = storyboard(plan, o.storyboard);
  for (const Picture& p : pictures) {
    fs::path path = fs::path(dir) / p.file;
    write_file(path, p.svg);
    r.svgs.push_back(path.string());
  }
  r.storyboard_page = (fs::path(dir) / "storyboard.html").string();
  write_file(r.storyboard_page, storyboard_page(plan, pictures));
  r.storyboard_seconds = since(t0);

  if (o.png) {
    auto t1 = std::chrono::steady_clock::now();
    std::string converter = find_png_converter();
    if (converter.empty()) {
      r.png_note = "no PNGs: rsvg-convert is not installed (Debian package librsvg2-bin)";
    } else {
      for (const std::string& svg : r.svgs) {
        std::string png = fs::path(svg).replace_extension(".png").string();
        if (!run({converter, "--format=png", "--output=" + png, svg})) {
          r.png_note = "rsvg-convert failed on " + svg;
          break;
        }
        r.pngs.push_back(png);
      }
    }
    r.png_seconds = since(t1);
  }

  if (o.viewer) {
    auto t2 = std::chrono::steady_clock::now();
    std::string html = viewer_html(plan);
    r.viewer = (fs::path(dir) / "viewer.html").string();
    write_file(r.viewer, html);
    r.viewer_bytes = html.size();
    r.viewer_seconds = since(t2);
  }
  return r;
}

}  // namespace betty::render
