// Mean and median filters, Sobel and the threshold against OpenCV with the
// same border (BORDER_REPLICATE).
#include "opencv_test_support.hpp"

#include <CppUTest/TestHarness.h>

#include "vision/filters.hpp"
#include "vision/sobel.hpp"
#include "vision/threshold.hpp"

using namespace app::vision;

TEST_GROUP(FiltersOpenCv) {
    cv::Mat in;
    void setup() override {
        cv::setNumThreads(1);
        in.create(61, 83, CV_8UC1);
        cv::theRNG().state = 42;
        cv::randu(in, 0, 256);
    }
    static ConstGrayView view(const cv::Mat& m) { return ConstGrayView{m.ptr<uint8_t>(0), m.cols, m.rows, static_cast<int>(m.step)}; }
    static GrayView view(cv::Mat& m) { return GrayView{m.ptr<uint8_t>(0), m.cols, m.rows, static_cast<int>(m.step)}; }
};

TEST(FiltersOpenCv, MeanEqualsCvBlurWithReplicatedBorder) {
    cv::Mat want;
    cv::blur(in, want, cv::Size(3, 3), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    cv::Mat got(in.size(), CV_8UC1);
    mean3x3(view(in), view(got));
    cv::Mat diff;
    cv::absdiff(want, got, diff);
    double worst = 0.0;
    cv::minMaxLoc(diff, nullptr, &worst);
    LONGS_EQUAL(0, static_cast<long>(worst));
}

TEST(FiltersOpenCv, MedianEqualsCvMedianBlur) {
    cv::Mat want;
    cv::medianBlur(in, want, 3);
    cv::Mat got(in.size(), CV_8UC1);
    median3x3(view(in), view(got));
    LONGS_EQUAL(0, cv::countNonZero(want != got));
}

TEST(FiltersOpenCv, RgbMedianEqualsCvMedianBlurPerChannel) {
    cv::Mat rgb(40, 50, CV_8UC3);
    cv::randu(rgb, 0, 256);
    cv::Mat want;
    cv::medianBlur(rgb, want, 3);
    cv::Mat got(rgb.size(), CV_8UC3);
    median3x3(ConstRgbView{reinterpret_cast<const Rgb*>(rgb.data), 50, 40, 50},
              RgbView{reinterpret_cast<Rgb*>(got.data), 50, 40, 50});
    cv::Mat diff = want != got;
    LONGS_EQUAL(0, cv::countNonZero(diff.reshape(1)));
}

TEST(FiltersOpenCv, SobelEqualsCvSobelBothDirections) {
    cv::Mat want_x;
    cv::Mat want_y;
    cv::Sobel(in, want_x, CV_16S, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
    cv::Sobel(in, want_y, CV_16S, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
    cv::Mat gx(in.size(), CV_16S);
    cv::Mat gy(in.size(), CV_16S);
    sobel3x3(view(in), ImageView<int16_t>{gx.ptr<int16_t>(0), in.cols, in.rows, in.cols},
             ImageView<int16_t>{gy.ptr<int16_t>(0), in.cols, in.rows, in.cols});
    LONGS_EQUAL(0, cv::countNonZero(want_x != gx));
    LONGS_EQUAL(0, cv::countNonZero(want_y != gy));
}

TEST(FiltersOpenCv, MagnitudeEqualsCvMagnitudeWithinRounding) {
    cv::Mat gx(in.size(), CV_16S);
    cv::Mat gy(in.size(), CV_16S);
    sobel3x3(view(in), ImageView<int16_t>{gx.ptr<int16_t>(0), in.cols, in.rows, in.cols},
             ImageView<int16_t>{gy.ptr<int16_t>(0), in.cols, in.rows, in.cols});
    cv::Mat mag(in.size(), CV_16U);
    gradient_magnitude(ImageView<const int16_t>{gx.ptr<int16_t>(0), in.cols, in.rows, in.cols},
                       ImageView<const int16_t>{gy.ptr<int16_t>(0), in.cols, in.rows, in.cols},
                       ImageView<uint16_t>{mag.ptr<uint16_t>(0), in.cols, in.rows, in.cols});
    cv::Mat fx;
    cv::Mat fy;
    cv::Mat want;
    gx.convertTo(fx, CV_32F);
    gy.convertTo(fy, CV_32F);
    cv::magnitude(fx, fy, want);
    cv::Mat got;
    mag.convertTo(got, CV_32F);
    double worst = 0.0;
    cv::minMaxLoc(cv::abs(want - got), nullptr, &worst);
    CHECK(worst <= 0.5 + 1e-3);
}

TEST(FiltersOpenCv, SmoothedThresholdEqualsOpenCvComposition) {
    // Eq. 2.13 as OpenCV: original <= blur(original) + offset.
    cv::Mat smoothed;
    cv::blur(in, smoothed, cv::Size(3, 3), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    cv::Mat o16;
    cv::Mat s16;
    in.convertTo(o16, CV_16S);
    smoothed.convertTo(s16, CV_16S);
    const cv::Mat want = (o16 <= s16 + 7) / 255;
    cv::Mat scratch(in.size(), CV_8UC1);
    cv::Mat got(in.size(), CV_8UC1);
    threshold_against_mean(view(in), 7, view(scratch), view(got));
    LONGS_EQUAL(0, cv::countNonZero(want != got));
}
