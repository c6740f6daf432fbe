//! \file sim_options.hpp
//! The command line of b21r-sim (../shared/CONTRACTS.md section 2):
//!   b21r-sim WORLD [--config FILE] [--known-start] [--sensors sonar|vision|both]
//!            [--method seed|best] [--trace CSV] [--max-time S] [--seed N]
//!            [--console stdio] [--out DIR] [--record FILE] [--render-threads 1|2]
//! Pure parsing, like fw_options: nothing is opened, and a bad command line
//! changes nothing.
#pragma once

#include <cstdint>

#include "fw_options.hpp"

namespace fw {

enum class SimSensors : unsigned char { sonar, vision, both, };
enum class NavMethod : unsigned char { seed, best, };

struct SimOptions {
    const char* world_path = nullptr;
    const char* config_path = nullptr;
    bool known_start = false;
    SimSensors sensors = SimSensors::both;
    NavMethod method = NavMethod::best;
    const char* trace_path = nullptr;
    const char* record_path = nullptr;  //!< --record: the firmware's side of the run, for b21r-replay
    //! Virtual seconds before the run ends as a timeout. The thesis' runs take
    //! about a minute at 0.1 m/s; five minutes leaves room for slow worlds.
    double max_time_s = 300.0;
    uint64_t seed = 1;
    bool console_stdio = false;  //!< interactive: virtual time then follows the wall clock
    const char* out_dir = nullptr;
    //! Threads that draw the simulated camera's frames (CameraRenderer's band
    //! helper): the same frames either way, 2 faster where a CPU is free.
    int render_threads = 2;
};

//! Parses argv[1..]. Flags as fw_options (value after a space or '=').
ParseResult parse_sim_options(int argc, const char* const* argv, SimOptions* options);

const char* sim_usage();

}  // namespace fw
