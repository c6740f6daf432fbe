// OpenCV in the CppUTest binaries: its headers use placement new, which
// CppUTest's force-included new-macro breaks, so it is undefined first (the
// tests here allocate through OpenCV, not through new). OpenCV keeps one-time
// caches on the heap (thread pool, TLS): the warm-up below makes them before
// CppUTest's leak checker starts, so the tests keep leak checking on.
#pragma once

#ifdef new
#undef new
#endif
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <vector>

// OpenCV allocates its per-thread state and caches on first use and keeps
// them; doing that first use from a static initialiser, before CppUTest
// watches any test, keeps them out of its leak reports. One instance for
// every test file (an inline variable).
struct OpenCvWarmUp {
    OpenCvWarmUp() {
        cv::setNumThreads(1);
        cv::Mat m(16, 16, CV_8UC1, cv::Scalar(0));
        cv::Mat c3(16, 16, CV_8UC3, cv::Scalar(0));
        cv::randu(m, 0, 2);
        cv::randu(c3, 0, 256);
        cv::Mat out;
        const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
        cv::dilate(m, out, k);
        cv::erode(m, out, k);
        cv::blur(m, out, cv::Size(3, 3), cv::Point(-1, -1), cv::BORDER_REPLICATE);
        cv::medianBlur(m, out, 3);
        cv::medianBlur(c3, out, 3);
        cv::Sobel(m, out, CV_16S, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
        std::vector<cv::Mat> channels;
        cv::split(c3, channels);
        std::vector<cv::Vec3f> lines;
        cv::HoughLines(m, lines, 1.0, 0.0174533, 1);
        std::vector<cv::Point2f> points{{1.0f, 1.0f}, {2.0f, 2.0f}};
        std::vector<cv::Vec3d> point_lines;
        cv::HoughLinesPointSet(points, point_lines, 2, 1, -50.0, 50.0, 1.0, 0.0, 3.14159, 0.0174533);
        (void)cv::countNonZero(m);
    }
};
inline OpenCvWarmUp g_opencv_warm_up;
