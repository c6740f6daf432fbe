// Xia's thinning beside OpenCV's ximgproc::thinning (Zhang-Suen 1984 and
// Guo-Hall 1989), as a differential oracle. They are different algorithms,
// so the outputs are not compared pixel for pixel; instead:
//   * all three keep the topology (objects, holes) on our shapes;
//   * Xia's skeleton has a similar number of pixels (a ratio range);
//   * the skeletons lie close: mean chamfer distance within a pixel, and a
//     symmetric Hausdorff bound set by the branch ends (see Bounds below).
// OpenCV never touches the image's outermost rows and columns, so every
// input gets a 2-pixel white frame before the comparison: otherwise an
// object touching the border keeps an unthinned edge in OpenCV's output only
// (vision-v4l2.md section 1.2), which measures OpenCV's border rule, not the
// algorithms.
#include <CppUTest/TestHarness.h>

#include <dlfcn.h>
#include <dirent.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "opencv/opencv_support.hpp"
#include "unit/app/thinning_properties.hpp"
#include "vision/thinning.hpp"

using thin_test::Mask;

namespace {

// Bounds, and why (measured worst cases on this suite in brackets).
struct Bounds {
    double ratio_min;     // Xia pixels / OpenCV pixels
    double ratio_max;
    double hausdorff_px;  // symmetric Hausdorff
    double chamfer_px;    // mean chamfer
};
// Mean chamfer is the tight statement: the centre lines coincide within a
// pixel everywhere [<= 0.71 px]. Hausdorff measures the worst single pixel,
// which is always at a branch end: Zhang-Suen forks into the corners of a
// band's square end (a branch about half the width times sqrt 2 long) where
// Xia's 4-disk front ends in one point, so the Hausdorff bound grows with
// the width: 4 px on bars up to 10 px thick [3.6], 8 px on crossing 6-10 px
// bands whose ends are cut square by the frame [7.2], 9 px on thresholded
// real images [8.6, the matplotlib logo's letters against Zhang-Suen].
// Counts: Xia keeps 4-connected staircases on diagonals (up to sqrt 2 more
// pixels than an 8-connected line) and Guo-Hall is the thinnest, so Xia has
// 0.6 to 1.9 times OpenCV's pixels [0.72 .. 1.78].
constexpr Bounds kShapeBounds{0.6, 1.9, 4.0, 1.0};
constexpr Bounds kBandBounds{0.6, 1.9, 8.0, 1.0};
constexpr Bounds kImageBounds{0.6, 1.9, 9.0, 1.0};
// Random blobs are compared with Guo-Hall only [ratio 1.12 .. 1.68,
// Hausdorff 6.4, chamfer 0.65]: Zhang-Suen is known to erase two-pixel-wide
// diagonal pieces and 2x2 squares, which the blobs have (against it: ratio
// up to 7.7, chamfer up to 3.5, since whole branches are missing).
constexpr Bounds kBlobBounds{0.8, 1.9, 7.0, 1.0};

app::vision::XiaWorkspace g_workspace;

Mask with_frame(const Mask& in, int frame) {
    Mask out(in.width + 2 * frame, in.height + 2 * frame);
    for (int r = 0; r < in.height; ++r) {
        for (int c = 0; c < in.width; ++c) {
            out.at(r + frame, c + frame) = in.at(r, c);
        }
    }
    return out;
}

Mask xia(const Mask& in) {
    Mask out = in;
    (void)app::vision::xia_thin(out.view(), g_workspace);
    return out;
}

Mask opencv_thin(const Mask& in, int type) {
    cv::Mat src(in.height, in.width, CV_8UC1);
    for (int r = 0; r < in.height; ++r) {
        for (int c = 0; c < in.width; ++c) {
            src.at<uint8_t>(r, c) = in.at(r, c) != 0 ? 255 : 0;
        }
    }
    cv::Mat dst;
    cv::ximgproc::thinning(src, dst, type);
    Mask out(in.width, in.height);
    for (int r = 0; r < in.height; ++r) {
        for (int c = 0; c < in.width; ++c) {
            out.at(r, c) = dst.at<uint8_t>(r, c) != 0 ? 1 : 0;
        }
    }
    return out;
}

struct Worst {
    double ratio_min = 10.0;
    double ratio_max = 0.0;
    double hausdorff_px = 0.0;
    double chamfer_px = 0.0;
    int compared = 0;
};

void compare(const std::string& name, const Mask& raw, Worst& worst, const Bounds& bounds, bool check_topology,
             bool with_zhang_suen = true) {
    const Mask in = with_frame(raw, 2);
    if (in.count() == 0) {
        return;
    }
    const Mask x = xia(in);
    const int types[2] = {cv::ximgproc::THINNING_ZHANGSUEN, cv::ximgproc::THINNING_GUOHALL};
    const char* type_names[2] = {"Zhang-Suen", "Guo-Hall"};
    for (int t = with_zhang_suen ? 0 : 1; t < 2; ++t) {
        const Mask o = opencv_thin(in, types[t]);
        const std::string what = name + " vs " + type_names[t];
        if (check_topology) {
            LONGS_EQUAL_TEXT(thin_test::objects(in), thin_test::objects(o), (what + ": OpenCV objects").c_str());
            LONGS_EQUAL_TEXT(thin_test::holes(in), thin_test::holes(o), (what + ": OpenCV holes").c_str());
        }
        LONGS_EQUAL_TEXT(thin_test::objects(in), thin_test::objects(x), (what + ": Xia objects").c_str());
        LONGS_EQUAL_TEXT(thin_test::holes(in), thin_test::holes(x), (what + ": Xia holes").c_str());
        const double ratio = static_cast<double>(x.count()) / static_cast<double>(o.count() > 0 ? o.count() : 1);
        const double h = thin_test::hausdorff_px(x, o);
        const double chamfer = thin_test::mean_chamfer_px(x, o);
        worst.chamfer_px = std::max(worst.chamfer_px, chamfer);
        if (std::getenv("B21R_THIN_REPORT") != nullptr) {
            std::printf("\n    %s: ratio %.2f hausdorff %.2f chamfer %.2f", what.c_str(), ratio, h, chamfer);
        }
        worst.ratio_min = std::min(worst.ratio_min, ratio);
        worst.ratio_max = std::max(worst.ratio_max, ratio);
        worst.hausdorff_px = std::max(worst.hausdorff_px, h);
        ++worst.compared;
        CHECK_TEXT(ratio >= bounds.ratio_min && ratio <= bounds.ratio_max,
                   (what + ": pixel count ratio " + std::to_string(ratio)).c_str());
        CHECK_TEXT(h <= bounds.hausdorff_px, (what + ": Hausdorff " + std::to_string(h) + " px").c_str());
        CHECK_TEXT(chamfer <= bounds.chamfer_px, (what + ": mean chamfer " + std::to_string(chamfer) + " px").c_str());
    }
}

void print(const char* what, const Worst& worst) {
    std::printf("\n  %s: %d comparisons, Xia/OpenCV pixel ratio %.2f..%.2f, worst Hausdorff %.2f px, worst mean chamfer %.2f px\n",
                what, worst.compared, worst.ratio_min, worst.ratio_max, worst.hausdorff_px, worst.chamfer_px);
}

// ---- sample images -----------------------------------------------------------------------------

// PGM/PBM (P1, P2, P4, P5) as grey levels 0..255.
bool read_pnm(const std::string& path, int& width, int& height, std::vector<uint8_t>& grey) {
    std::ifstream file(path, std::ios::binary);
    std::string magic;
    file >> magic;
    auto next_int = [&file]() {
        int value = -1;
        while (file >> std::ws && file.peek() == '#') {
            std::string comment;
            std::getline(file, comment);
        }
        file >> value;
        return value;
    };
    if (magic != "P1" && magic != "P2" && magic != "P4" && magic != "P5") {
        return false;
    }
    width = next_int();
    height = next_int();
    const int max_value = (magic == "P1" || magic == "P4") ? 1 : next_int();
    if (width <= 0 || height <= 0 || max_value <= 0 || width > 640 || height > 480) {
        return false;
    }
    grey.assign(static_cast<size_t>(width * height), 0);
    if (magic == "P4") {
        file.get();
        const int row_bytes = (width + 7) / 8;
        std::vector<char> row(static_cast<size_t>(row_bytes));
        for (int r = 0; r < height; ++r) {
            file.read(row.data(), row_bytes);
            for (int c = 0; c < width; ++c) {
                const bool black = (static_cast<uint8_t>(row[static_cast<size_t>(c / 8)]) >> (7 - c % 8)) & 1;
                grey[static_cast<size_t>(r * width + c)] = black ? 0 : 255;
            }
        }
    } else if (magic == "P5") {
        file.get();
        std::vector<char> bytes(static_cast<size_t>(width * height));
        file.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        for (size_t i = 0; i < bytes.size(); ++i) {
            grey[i] = static_cast<uint8_t>(static_cast<uint8_t>(bytes[i]) * 255 / max_value);
        }
    } else {
        for (auto& g : grey) {
            const int v = next_int();
            g = static_cast<uint8_t>(magic == "P1" ? (v != 0 ? 0 : 255) : v * 255 / max_value);
        }
    }
    return static_cast<bool>(file) || file.eof();
}

// PNG through OpenCV's imgcodecs, loaded at run time: the test binary is
// linked with ximgproc, imgproc and core only. The library is opened and its
// first imread made by a static initialiser, before CppUTest's leak checker
// watches any test: imgcodecs allocates its codec registry on first use and
// keeps it.
// The PNM test images Python ships, and PNG samples in /usr/share (those
// missing on a machine are skipped).
const char* const kSampleImages[] = {
    "/root/.pyenv/versions/3.13.0/lib/python3.13/test/test_email/data/python.pgm",
    "/root/.pyenv/versions/3.13.0/lib/python3.13/test/test_email/data/python.pbm",
    "/root/.pyenv/versions/3.7.16/lib/python3.7/test/imghdrdata/python.pgm",
    "/usr/lib/python3.11/test/imghdrdata/python.pgm",
    "/usr/share/matplotlib/mpl-data/sample_data/logo2.png",
    "/usr/share/doc/libpng-dev/examples/pngtest.png",
    "/usr/share/icons/Adwaita/256x256/legacy/folder.png",
    "/usr/share/icons/Adwaita/256x256/legacy/user-trash.png",
    "/usr/share/icons/Adwaita/256x256/legacy/face-smile.png",
    "/usr/share/icons/Adwaita/256x256/legacy/printer.png",
    "/usr/share/icons/Adwaita/256x256/legacy/system-search.png",
    "/usr/share/icons/Adwaita/256x256/legacy/edit-find.png",
};

using Imread = cv::Mat (*)(const std::string&, int);
Imread load_imread() {
    void* library = dlopen("libopencv_imgcodecs.so.406", RTLD_NOW);
    if (library == nullptr) {
        return nullptr;
    }
    // cv::imread(const std::string&, int), mangled for libstdc++'s C++11 ABI.
    void* symbol = dlsym(library, "_ZN2cv6imreadERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEi");
    if (symbol == nullptr) {
        return nullptr;
    }
    Imread imread = nullptr;
    std::memcpy(&imread, &symbol, sizeof(imread));
    for (const char* path : kSampleImages) {
        if (!std::ifstream(path).good()) {
            continue;
        }
        const cv::Mat image = imread(path, 0);
        if (!image.empty()) {
            // OpenCV keeps an object it creates on its first large thinning
            // (a library singleton): create it here too.
            cv::Mat thin;
            cv::ximgproc::thinning(image > 128, thin, cv::ximgproc::THINNING_ZHANGSUEN);
        }
    }
    return imread;
}
const Imread g_imread = load_imread();

bool read_png(const std::string& path, int& width, int& height, std::vector<uint8_t>& grey) {
    if (g_imread == nullptr) {
        return false;
    }
    const cv::Mat image = g_imread(path, 0 /* IMREAD_GRAYSCALE */);
    if (image.empty() || image.cols > 636 || image.rows > 476) {
        return false;
    }
    width = image.cols;
    height = image.rows;
    grey.assign(static_cast<size_t>(width * height), 0);
    for (int r = 0; r < height; ++r) {
        for (int c = 0; c < width; ++c) {
            grey[static_cast<size_t>(r * width + c)] = image.at<uint8_t>(r, c);
        }
    }
    return true;
}

// Dark pixels (below the mean grey level) are the object.
Mask threshold_dark(int width, int height, const std::vector<uint8_t>& grey) {
    double mean = 0.0;
    for (uint8_t g : grey) {
        mean += g;
    }
    mean /= static_cast<double>(grey.size());
    Mask m(width, height);
    for (size_t i = 0; i < grey.size(); ++i) {
        m.pixels[i] = grey[i] < mean ? 1 : 0;
    }
    return m;
}

std::vector<std::string> sample_images() {
    std::vector<std::string> paths;
    for (const char* path : kSampleImages) {
        std::ifstream probe(path);
        if (probe.good()) {
            paths.push_back(path);
        }
    }
    return paths;
}

}  // namespace

TEST_GROUP(XiaVersusOpenCv) {};

TEST(XiaVersusOpenCv, AgreesWithOpenCvOnBarsOfThicknessThreeToTenAtSixAngles) {
    Worst worst;
    const double angles[] = {0.0, 15.0, 30.0, 45.0, 60.0, 90.0};
    for (int thickness = 3; thickness <= 10; ++thickness) {
        for (double angle : angles) {
            Mask m(90, 70);
            const double a = angle * M_PI / 180.0;
            thin_test::draw_thick_segment(m, 45 - 28 * std::cos(a), 35 - 28 * std::sin(a), 45 + 28 * std::cos(a),
                                          35 + 28 * std::sin(a), thickness);
            compare("bar t=" + std::to_string(thickness) + " a=" + std::to_string(angle), m, worst, kShapeBounds, true);
        }
    }
    print("bars", worst);
}

TEST(XiaVersusOpenCv, AgreesWithOpenCvOnCrossingTapeBands) {
    Worst worst;
    for (int width = 6; width <= 10; ++width) {
        for (int angle = 0; angle < 90; angle += 10) {
            Mask m(160, 120);
            thin_test::draw_band(m, 80, 60, angle, width);
            thin_test::draw_band(m, 80, 60, angle + 90, width);
            compare("bands w=" + std::to_string(width) + " a=" + std::to_string(angle), m, worst, kBandBounds, true);
        }
    }
    print("crossing tape bands", worst);
}

TEST(XiaVersusOpenCv, AgreesWithOpenCvOnARingACrossAnLAndAT) {
    Worst worst;
    Mask ring(60, 60);
    thin_test::fill_disc(ring, 30, 30, 25);
    thin_test::fill_disc(ring, 30, 30, 15, 0);
    compare("ring", ring, worst, kShapeBounds, true);
    Mask cross(50, 50);
    thin_test::fill_rect(cross, 20, 3, 9, 44);
    thin_test::fill_rect(cross, 3, 20, 44, 9);
    compare("cross", cross, worst, kShapeBounds, true);
    Mask ell(50, 50);
    thin_test::fill_rect(ell, 5, 5, 40, 8);
    thin_test::fill_rect(ell, 37, 5, 8, 40);
    compare("L", ell, worst, kShapeBounds, true);
    Mask tee(50, 50);
    thin_test::fill_rect(tee, 5, 5, 7, 40);
    thin_test::fill_rect(tee, 5, 22, 40, 7);
    compare("T", tee, worst, kShapeBounds, true);
    print("ring, cross, L, T", worst);
}

TEST(XiaVersusOpenCv, AgreesWithGuoHallOnRandomBlobs) {
    // Blobs have many corners, where the algorithms' branches differ most.
    Worst worst;
    for (unsigned seed = 0; seed < 60; ++seed) {
        compare("blob seed " + std::to_string(seed), thin_test::random_blobs(seed, 60, 50), worst, kBlobBounds, true,
                false);
    }
    print("random blobs", worst);
}

TEST(XiaVersusOpenCv, AgreesWithOpenCvOnTheSampleImagesOnThisMachine) {
    Worst worst;
    int images = 0;
    for (const std::string& path : sample_images()) {
        int width = 0;
        int height = 0;
        std::vector<uint8_t> grey;
        const bool is_png = path.size() > 4 && path.compare(path.size() - 4, 4, ".png") == 0;
        if (!(is_png ? read_png(path, width, height, grey) : read_pnm(path, width, height, grey))) {
            continue;
        }
        ++images;
        compare(path, threshold_dark(width, height, grey), worst, kImageBounds, false);
    }
    std::printf("\n  sample images found and compared: %d\n", images);
    CHECK(images >= 1);
    print("sample images", worst);
}
