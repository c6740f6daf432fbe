// The lookup-table classifier against the thesis' inequalities composed of
// OpenCV calls (eqs. 4.1, 4.2, 5.12 and the brightness guard) on a frame of
// random colours.
#include "opencv_test_support.hpp"

#include <CppUTest/TestHarness.h>

#include "vision/classify.hpp"

using namespace app::vision;

TEST_GROUP(ClassifyOpenCv) {
    void setup() override {
        cv::setNumThreads(1);
    }
};

TEST(ClassifyOpenCv, MasksEqualTheOpenCvComposition) {
    cv::Mat rgb(240, 320, CV_8UC3);
    cv::theRNG().state = 7;
    cv::randu(rgb, 0, 256);
    cv::Mat ch[3];
    cv::split(rgb, ch);
    cv::Mat r;
    cv::Mat g;
    cv::Mat b;
    ch[0].convertTo(r, CV_32S);
    ch[1].convertTo(g, CV_32S);
    ch[2].convertTo(b, CV_32S);
    const cv::Mat red = (10 * r > 18 * g) & (10 * r > 17 * b) & (r > kMinTapeLevel);
    const cv::Mat green = (10 * g > 13 * r) & (10 * g > 13 * b) & (g > kMinTapeLevel);
    const cv::Mat blue = (b > kMinBlueLevel) & (100 * b > 128 * r) & (100 * b > 110 * g);
    const cv::Mat want_tape = (red | green) / 255;
    const cv::Mat want_blue = blue / 255;
    cv::Mat tape(rgb.size(), CV_8UC1);
    cv::Mat blue_mask(rgb.size(), CV_8UC1);
    ClassifyOutputs out;
    out.tape_mask = GrayView{tape.ptr<uint8_t>(0), 320, 240, 320};
    out.blue_mask = GrayView{blue_mask.ptr<uint8_t>(0), 320, 240, 320};
    const ClassCounts counts = classify(ConstRgbView{reinterpret_cast<const Rgb*>(rgb.data), 320, 240, 320}, out);
    LONGS_EQUAL(0, cv::countNonZero(want_tape != tape));
    LONGS_EQUAL(0, cv::countNonZero(want_blue != blue_mask));
    LONGS_EQUAL(cv::countNonZero(red), counts.red);
    LONGS_EQUAL(cv::countNonZero(green), counts.green);
    LONGS_EQUAL(cv::countNonZero(blue), counts.blue);
}
