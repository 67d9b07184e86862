// Silences the process's stderr (file descriptor 2) while an object lives: OctoMap's readers and
// writers print progress ("Reading binary octree type OcTree", "Writing 21293 nodes to output
// stream... done.") with fprintf(stderr) and std::cerr, which betty's --quiet cannot otherwise
// stop. Only around calls that do nothing else (the inputs are checked before: docs/geometry.md,
// "Budgets"); single-threaded use.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>

namespace betty::geometry {

class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    std::cerr.flush();
    saved_ = dup(2);
    const int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) dup2(null, 2);
    if (null >= 0) close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    std::cerr.flush();
    if (saved_ >= 0) {
      dup2(saved_, 2);
      close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace betty::geometry
