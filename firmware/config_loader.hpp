//! \file config_loader.hpp
//! Reads a --config file whole into a static buffer and checks it
//! (config_file.hpp). Shared by b21r-fw and b21r-sim; at start-up only.
#pragma once

namespace fw {

//! Prints "<program>: FILE:LINE: ..." (or the reason the file cannot be read)
//! to stderr and returns false on any error.
bool load_config_file(const char* program, const char* path);

}  // namespace fw
