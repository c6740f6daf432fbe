// b21r-vision's per-stage commands: classify, dilate.
#include <cstdio>
#include <cstring>

#include "commands.hpp"
#include "vision/classify.hpp"
#include "vision/morphology.hpp"
#include "vision_io.hpp"

namespace vision_tool {
namespace {

RgbBuffer g_frame;
MaskBuffer g_mask_a;
MaskBuffer g_mask_b;
MaskBuffer g_mask_c;

bool wants_help(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
            return true;
        }
    }
    return false;
}

}  // namespace

int cmd_classify(int argc, char** argv) {
    const char* kUsage =
        "usage: b21r-vision classify IN.ppm OUT.pbm [--blue OUT.pbm] [--classes OUT.pgm]\n"
        "Writes the tape mask (red or green pixels, eqs. 4.1 and 4.2) as a PBM, optionally the\n"
        "blue obstacle-base mask (eq. 5.12) and the class image (1 red, 2 green, 4 blue),\n"
        "and prints the counts and conditions 4.3-4.4 as one JSON object.\n";
    if (wants_help(argc, argv)) {
        std::fputs(kUsage, stdout);
        return kExitOk;
    }
    const char* in = nullptr;
    const char* out = nullptr;
    const char* blue_out = nullptr;
    const char* classes_out = nullptr;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--blue") == 0 || std::strcmp(argv[i], "--classes") == 0) {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "b21r-vision: classify: %s needs a file\n", argv[i]);
                return kExitUsageError;
            }
            (std::strcmp(argv[i], "--blue") == 0 ? blue_out : classes_out) = argv[i + 1];
            ++i;
        } else if (argv[i][0] == '-') {
            std::fprintf(stderr, "b21r-vision: classify: unknown flag '%s'\n%s", argv[i], kUsage);
            return kExitUsageError;
        } else if (in == nullptr) {
            in = argv[i];
        } else if (out == nullptr) {
            out = argv[i];
        } else {
            std::fprintf(stderr, "b21r-vision: classify: unexpected argument '%s'\n", argv[i]);
            return kExitUsageError;
        }
    }
    if (in == nullptr || out == nullptr) {
        std::fprintf(stderr, "%s", kUsage);
        return kExitUsageError;
    }
    if (!load_rgb(in, &g_frame)) {
        return kExitUsageError;
    }
    const int w = g_frame.width;
    const int h = g_frame.height;
    g_mask_a.set_size(w, h);
    g_mask_b.set_size(w, h);
    g_mask_c.set_size(w, h);
    app::vision::ClassifyOutputs outputs;
    outputs.tape_mask = g_mask_a.view();
    outputs.blue_mask = g_mask_b.view();
    outputs.class_image = g_mask_c.view();
    const app::vision::ClassCounts counts = app::vision::classify(g_frame.view(), outputs);
    if (!save_mask(out, g_mask_a.view()) || (blue_out != nullptr && !save_mask(blue_out, g_mask_b.view())) ||
        (classes_out != nullptr && !save_gray(classes_out, g_mask_c.view()))) {
        return kExitUsageError;
    }
    std::printf("{\"width\": %d, \"height\": %d, \"red\": %d, \"green\": %d, \"blue\": %d, \"tapes_in_view\": %s}\n",
                w, h, counts.red, counts.green, counts.blue, app::vision::tapes_in_view(counts) ? "true" : "false");
    return kExitOk;
}

int cmd_dilate(int argc, char** argv) {
    const char* kUsage =
        "usage: b21r-vision dilate IN.pbm OUT.pbm [--erode]\n"
        "The thesis' 3x3 dilation (section 4.3, eq. 2.7), or erosion (eq. 2.6) with --erode.\n";
    if (wants_help(argc, argv)) {
        std::fputs(kUsage, stdout);
        return kExitOk;
    }
    const char* in = nullptr;
    const char* out = nullptr;
    bool erode = false;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--erode") == 0) {
            erode = true;
        } else if (argv[i][0] == '-') {
            std::fprintf(stderr, "b21r-vision: dilate: unknown flag '%s'\n%s", argv[i], kUsage);
            return kExitUsageError;
        } else if (in == nullptr) {
            in = argv[i];
        } else if (out == nullptr) {
            out = argv[i];
        } else {
            std::fprintf(stderr, "b21r-vision: dilate: unexpected argument '%s'\n", argv[i]);
            return kExitUsageError;
        }
    }
    if (in == nullptr || out == nullptr) {
        std::fprintf(stderr, "%s", kUsage);
        return kExitUsageError;
    }
    if (!load_mask(in, &g_mask_a)) {
        return kExitUsageError;
    }
    g_mask_b.set_size(g_mask_a.width, g_mask_a.height);
    if (erode) {
        app::vision::erode3x3(g_mask_a.view(), g_mask_b.view());
    } else {
        app::vision::dilate3x3(g_mask_a.view(), g_mask_b.view());
    }
    return save_mask(out, g_mask_b.view()) ? kExitOk : kExitUsageError;
}

}  // namespace vision_tool
