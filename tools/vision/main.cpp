// b21r-vision: the firmware's vision pipeline on image files, stage by stage,
// for tuning and debugging (../shared/CONTRACTS.md section 2). Every stage
// is the firmware's own code (app/vision), run on PNM files.
//
// Exit status: 0 on success, 2 for a usage or input-file error (naming the
// flag or the file), 1 for a device error (capture).
#include <cstdio>
#include <cstring>

#include "commands.hpp"
#include "vision_io.hpp"

namespace {

struct Command {
    const char* name;
    const char* synopsis;
    int (*run)(int argc, char** argv);  // argv[0] is the command's name
};

const Command kCommands[] = {
    {"localize", "localize IN.ppm                                            the pose in the tape frame (chapter 4)",
     vision_tool::cmd_localize},
    {"thin", "thin IN.pbm OUT.pbm                                         Xia's skeleton (section 3.2)",
     vision_tool::cmd_thin},
    {"hough", "hough IN.pbm [--peaks N]                                   lines, strongest first (section 3.4)",
     vision_tool::cmd_hough},
    {"topview", "topview IN.pbm OUT.pbm                                    onto the floor, 0.5 cm cells (section 4.5)",
     vision_tool::cmd_topview},
    {"bench", "bench IN.ppm [--iterations N]                              the pipeline's time per frame and stage",
     vision_tool::cmd_bench},
    {"classify", "classify IN.ppm OUT.pbm [--blue OUT.pbm] [--classes OUT.pgm]   colour classes (eqs. 4.1, 4.2, 5.12)",
     vision_tool::cmd_classify},
    {"dilate", "dilate IN.pbm OUT.pbm [--erode]                             3x3 dilation (or erosion) (eqs. 2.6, 2.7)",
     vision_tool::cmd_dilate},
    {"capture", "capture DEVICE OUT.ppm [--frames N] [--input K] [--std pal|ntsc]   grab through the firmware's path",
     vision_capture},
};

void usage(std::FILE* out) {
    std::fprintf(out,
                 "usage: b21r-vision COMMAND ARGS...\n"
                 "\n"
                 "The B21r firmware's vision pipeline on image files (PPM/PGM/PBM), stage by stage.\n"
                 "\n");
    for (const Command& command : kCommands) {
        std::fprintf(out, "  %s\n", command.synopsis);
    }
    std::fprintf(out, "\n  b21r-vision COMMAND --help   more on one command\n");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        usage(stderr);
        return vision_tool::kExitUsageError;
    }
    if (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
        usage(stdout);
        return vision_tool::kExitOk;
    }
    for (const Command& command : kCommands) {
        if (std::strcmp(argv[1], command.name) == 0) {
            return command.run(argc - 1, argv + 1);
        }
    }
    std::fprintf(stderr, "b21r-vision: unknown command '%s' (see --help)\n", argv[1]);
    return vision_tool::kExitUsageError;
}
