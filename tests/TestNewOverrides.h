// Force-included (-include) into every test source: library headers that
// define their own operator new or use placement new come first, then
// CppUTest's new-macros, which add the file and line to every leak report.
// (Including the macros before Eigen or libstdc++ does not compile.)
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <CppUTest/MemoryLeakDetectorNewMacros.h>
