//! \file commands.hpp
//! b21r-vision's subcommands; each takes argv from its own name on.
#pragma once

namespace vision_tool {

int cmd_classify(int argc, char** argv);
int cmd_dilate(int argc, char** argv);
int cmd_thin(int argc, char** argv);
int cmd_hough(int argc, char** argv);
int cmd_topview(int argc, char** argv);
int cmd_localize(int argc, char** argv);
int cmd_bench(int argc, char** argv);

}  // namespace vision_tool

//! b21r-vision capture (tools/vision/cmd_capture.cpp): the firmware's own
//! capture path on a device or a ppm: directory.
int vision_capture(int argc, char** argv);

namespace vision_tool {

}  // namespace vision_tool
