// Dilation and erosion (eqs. 2.6-2.7) against cv::dilate and cv::erode with
// OpenCV's default border, which is ours (outside pixels never decide).
#include "opencv_test_support.hpp"

#include <CppUTest/TestHarness.h>

#include <cstdlib>

#include "vision/morphology.hpp"

using namespace app::vision;

namespace {
constexpr int kW = 157;  // odd sizes: the word loop's tail runs
constexpr int kH = 43;
}  // namespace

TEST_GROUP(MorphologyOpenCv) {
    void setup() override {
        cv::setNumThreads(1);
    }
    cv::Mat random_mask(int percent, unsigned seed) {
        std::srand(seed);
        cv::Mat m(kH, kW, CV_8UC1);
        for (int r = 0; r < kH; ++r) {
            for (int c = 0; c < kW; ++c) {
                m.at<uint8_t>(r, c) = static_cast<uint8_t>(std::rand() % 100 < percent ? 1 : 0);
            }
        }
        return m;
    }
    static ConstGrayView view(const cv::Mat& m) { return ConstGrayView{m.ptr<uint8_t>(0), m.cols, m.rows, static_cast<int>(m.step)}; }
    static GrayView view(cv::Mat& m) { return GrayView{m.ptr<uint8_t>(0), m.cols, m.rows, static_cast<int>(m.step)}; }
};

TEST(MorphologyOpenCv, FastDilationEqualsCvDilate) {
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
    for (int percent : {1, 10, 50, 90}) {
        const cv::Mat in = random_mask(percent, static_cast<unsigned>(percent));
        cv::Mat want;
        cv::dilate(in, want, kernel);
        cv::Mat got(kH, kW, CV_8UC1);
        dilate3x3(view(in), view(got));
        LONGS_EQUAL(0, cv::countNonZero(want != got));
    }
}

TEST(MorphologyOpenCv, FastErosionEqualsCvErode) {
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
    for (int percent : {10, 50, 90, 99}) {
        const cv::Mat in = random_mask(percent, static_cast<unsigned>(percent));
        cv::Mat want;
        cv::erode(in, want, kernel);
        cv::Mat got(kH, kW, CV_8UC1);
        erode3x3(view(in), view(got));
        LONGS_EQUAL(0, cv::countNonZero(want != got));
    }
}

TEST(MorphologyOpenCv, GreyMorphologyWithAnyElementEqualsOpenCv) {
    cv::Mat in(kH, kW, CV_8UC1);
    cv::randu(in, 0, 256);
    const StructuringElement elements[3] = {StructuringElement::box(5, 3), StructuringElement::cross3x3(),
                                            StructuringElement::box(7, 7)};
    for (const StructuringElement& s : elements) {
        cv::Mat kernel(s.height, s.width, CV_8UC1);
        for (int r = 0; r < s.height; ++r) {
            for (int c = 0; c < s.width; ++c) {
                kernel.at<uint8_t>(r, c) = s.contains(r, c) ? 1 : 0;
            }
        }
        cv::Mat want;
        cv::Mat got(kH, kW, CV_8UC1);
        cv::dilate(in, want, kernel);
        dilate(view(in), view(got), s);
        LONGS_EQUAL(0, cv::countNonZero(want != got));
        cv::erode(in, want, kernel);
        erode(view(in), view(got), s);
        LONGS_EQUAL(0, cv::countNonZero(want != got));
    }
}
