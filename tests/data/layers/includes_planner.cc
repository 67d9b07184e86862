// Compiled by tests/CMakeLists.txt against one library's include roots (Build.Layers*).
#include "planner/task.h"

int main() { return 0; }
