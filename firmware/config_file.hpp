//! \file config_file.hpp
//! The --config file: "key = value" lines, '#' comments, blank lines.
//!
//! The parameter table grows with the features (issue 7 gives every thesis
//! constant a key); until a key exists, naming it is an error, because a
//! silently ignored setting is worse than a refused one. Parsing is pure: the
//! caller reads the file; an error names FILE:LINE and nothing is applied.
#pragma once

#include <cstddef>

namespace fw {

struct ConfigError {
    bool failed;
    unsigned line;        //!< 1-based; 0 when the error is not on a line
    char message[192];    //!< "FILE:LINE: ..." ready to print
};

//! Checks every line of `text` (length bytes, need not be NUL-terminated).
ConfigError parse_config_text(const char* file_name, const char* text, size_t length);

}  // namespace fw
