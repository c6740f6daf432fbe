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

}  // namespace

int cmd_classify(int argc, char** argv) {
    const char* kUsage =
        "usage: b21r-vision classify IN.ppm OUT.pbm [--blue OUT.pbm] [--classes OUT.pgm]\n"
        "Writes the tape mask (red or green pixels, eqs. 4.1 and 4.2) as a PBM, optionally the\n"
        "blue obstacle-base mask (eq. 5.12) and the class image (1 red, 2 green, 4 blue),\n"
        "and prints the counts and conditions 4.3-4.4 as one JSON object.\n";
    if (wants_help(argc, argv, kUsage)) {
        return kExitOk;
    }
    const char* files[2] = {};
    const char* blue_out = nullptr;
    const char* classes_out = nullptr;
    const Flag flags[] = {{"--blue", &blue_out, nullptr}, {"--classes", &classes_out, nullptr}};
    if (!parse_args(argc, argv, kUsage, 2, files, flags, 2)) {
        return kExitUsageError;
    }
    const char* in = files[0];
    const char* out = files[1];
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
    if (wants_help(argc, argv, kUsage)) {
        return kExitOk;
    }
    const char* files[2] = {};
    bool erode = false;
    const Flag flags[] = {{"--erode", nullptr, &erode}};
    if (!parse_args(argc, argv, kUsage, 2, files, flags, 1)) {
        return kExitUsageError;
    }
    const char* in = files[0];
    const char* out = files[1];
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
