// The b21r-sim command line: see sim_options.hpp.
#include "sim_options.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace fw {
namespace {

// The longest run worth simulating: a day of virtual time.
constexpr double kMaxTimeLimit_s = 86400.0;

ParseResult fail(const char* format, const char* a, const char* b = "") {
    ParseResult result{ParseOutcome::usage_error, {}};
    (void)std::snprintf(result.message, sizeof result.message, format, a, b);
    return result;
}

bool flag_is(const char* argument, const char* name, const char** inline_value) {
    const size_t length = std::strlen(name);
    if (std::strncmp(argument, name, length) != 0) {
        return false;
    }
    if (argument[length] == '\0') {
        *inline_value = nullptr;
        return true;
    }
    if (argument[length] == '=') {
        *inline_value = argument + length + 1;
        return true;
    }
    return false;
}

}  // namespace

const char* sim_usage() {
    return "usage: b21r-sim WORLD [--config FILE] [--known-start] [--sensors sonar|vision|both]\n"
           "                [--method seed|best] [--trace CSV] [--max-time S] [--seed N]\n"
           "                [--console stdio] [--out DIR] [--record FILE] [--render-threads 1|2]\n"
           "\n"
           "The B21r firmware linked with the simulation HAL: a simulated robot, its sonar and\n"
           "rFLEX link, on a virtual clock that runs as fast as the CPU allows.\n"
           "\n"
           "  WORLD           a world file (format v1)\n"
           "  --config FILE   firmware parameters (as b21r-fw --config)\n"
           "  --known-start   hand the firmware the true start pose (skip localization)\n"
           "  --sensors S     which sensors steer: sonar, vision or both (default both)\n"
           "  --method M      seed (the thesis exactly) or best (default best)\n"
           "  --trace CSV     one row per control cycle: the true pose, the speeds, which VFH\n"
           "                  controller steered, the steering and target directions, ...\n"
           "  --max-time S    end the run as a timeout after S virtual seconds (default 300)\n"
           "  --seed N        seed of the simulation's randomness (default 1)\n"
           "  --console stdio the serial console on stdin/stdout; virtual time then follows the wall clock\n"
           "  --out DIR       write the run's telemetry, trace, histogram grids and the three\n"
           "                  plots (Figures 5.16-5.18, tools/plots/plot_run.py) to DIR\n"
           "  --record FILE   record the firmware's side of the run for b21r-replay FILE\n"
           "  --render-threads N\n"
           "                  threads that draw the simulated camera's frames: 2 (the default,\n"
           "                  where there is a second CPU) or 1; the frames are the same either way\n"
           "  -h, --help      this text\n"
           "\n"
           "The last line of stdout is one JSON object with the result. Exit status: 0, 2 for a\n"
           "usage, config or world file error, 1 when an output (--trace, --out) cannot be written.\n";
}

ParseResult parse_sim_options(int argc, const char* const* argv, SimOptions* options) {
    SimOptions parsed;
    for (int i = 1; i < argc; ++i) {
        const char* argument = argv[i];
        const char* value = nullptr;
        if (std::strcmp(argument, "--help") == 0 || std::strcmp(argument, "-h") == 0) {
            *options = parsed;
            return ParseResult{ParseOutcome::help, {}};
        }
        if (std::strcmp(argument, "--known-start") == 0) {
            parsed.known_start = true;
            continue;
        }
        if (argument[0] != '-') {
            if (parsed.world_path != nullptr) {
                return fail("unexpected argument '%s': b21r-sim takes one WORLD", argument);
            }
            parsed.world_path = argument;
            continue;
        }
        static const char* const kValued[] = {"--config", "--sensors", "--method", "--trace",
                                              "--max-time", "--seed", "--console", "--out", "--record",
                                              "--render-threads"};
        const char* flag = nullptr;
        for (const char* name : kValued) {
            if (flag_is(argument, name, &value)) {
                flag = name;
                break;
            }
        }
        if (flag == nullptr) {
            return fail("unknown flag '%s' (see --help)", argument);
        }
        if (value == nullptr) {
            if (i + 1 >= argc || std::strncmp(argv[i + 1], "--", 2) == 0) {
                return fail("%s needs a value (see --help)", flag);
            }
            value = argv[++i];
        }
        if (value[0] == '\0') {
            return fail("%s needs a non-empty value", flag);
        }
        if (std::strcmp(flag, "--config") == 0) {
            parsed.config_path = value;
        } else if (std::strcmp(flag, "--trace") == 0) {
            parsed.trace_path = value;
        } else if (std::strcmp(flag, "--record") == 0) {
            parsed.record_path = value;
        } else if (std::strcmp(flag, "--out") == 0) {
            parsed.out_dir = value;
        } else if (std::strcmp(flag, "--sensors") == 0) {
            if (std::strcmp(value, "sonar") == 0) {
                parsed.sensors = SimSensors::sonar;
            } else if (std::strcmp(value, "vision") == 0) {
                parsed.sensors = SimSensors::vision;
            } else if (std::strcmp(value, "both") == 0) {
                parsed.sensors = SimSensors::both;
            } else {
                return fail("--sensors '%s': expected sonar, vision or both", value);
            }
        } else if (std::strcmp(flag, "--method") == 0) {
            if (std::strcmp(value, "seed") == 0) {
                parsed.method = NavMethod::seed;
            } else if (std::strcmp(value, "best") == 0) {
                parsed.method = NavMethod::best;
            } else {
                return fail("--method '%s': expected seed or best", value);
            }
        } else if (std::strcmp(flag, "--console") == 0) {
            if (std::strcmp(value, "stdio") != 0) {
                return fail("--console '%s': the simulator's console is 'stdio'", value);
            }
            parsed.console_stdio = true;
        } else if (std::strcmp(flag, "--max-time") == 0) {
            char* end = nullptr;
            errno = 0;
            const double seconds = std::strtod(value, &end);
            if (errno != 0 || end == value || *end != '\0' || !(seconds > 0.0 && seconds <= kMaxTimeLimit_s)) {
                return fail("--max-time '%s': expected seconds, more than 0 and at most 86400", value);
            }
            parsed.max_time_s = seconds;
        } else if (std::strcmp(flag, "--render-threads") == 0) {
            if (std::strcmp(value, "1") != 0 && std::strcmp(value, "2") != 0) {
                return fail("--render-threads '%s': expected 1 or 2", value);
            }
            parsed.render_threads = value[0] - '0';
        } else if (std::strcmp(flag, "--seed") == 0) {
            char* end = nullptr;
            errno = 0;
            const unsigned long long seed = std::strtoull(value, &end, 10);
            if (errno != 0 || end == value || *end != '\0' || value[0] == '-') {
                return fail("--seed '%s': expected a non-negative whole number", value);
            }
            parsed.seed = seed;
        }
    }
    if (parsed.world_path == nullptr) {
        return fail("missing WORLD%s (see --help)", "");
    }
    *options = parsed;
    return ParseResult{ParseOutcome::run, {}};
}

}  // namespace fw
