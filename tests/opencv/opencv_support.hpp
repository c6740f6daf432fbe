// OpenCV in a CppUTest binary: TestNewOverrides.h (force-included) defines
// `new` as a macro for the leak detector, which breaks OpenCV's placement
// new. Include OpenCV through this header: it lifts the macro around
// OpenCV's headers and puts it back after.
#pragma once

#ifdef new
#undef new
#define B21R_OPENCV_SUPPORT_RESTORE_NEW
#endif

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

#ifdef B21R_OPENCV_SUPPORT_RESTORE_NEW
#undef B21R_OPENCV_SUPPORT_RESTORE_NEW
#include <CppUTest/MemoryLeakDetectorNewMacros.h>
#endif
