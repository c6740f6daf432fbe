//! \file config_loader.hpp
//! Reads a --config file whole and applies it to the parameters, all or
//! nothing (parameters.hpp). Shared by b21r-fw and b21r-sim; start-up only.
#pragma once

#include "parameters.hpp"

namespace fw {

//! Prints "<program>: FILE:LINE: ..." (or why the file cannot be read) to
//! stderr and returns false on any error, leaving `parameters` untouched.
bool load_config_file(const char* program, const char* path, Parameters* parameters);

}  // namespace fw
