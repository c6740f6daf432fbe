// The b21r-sim command line (../shared/CONTRACTS.md section 2).
#include <CppUTest/TestHarness.h>

#include "sim_options.hpp"

namespace {

struct Parsed {
    fw::ParseResult result;
    fw::SimOptions options;
};

template <size_t N>
Parsed parse(const char* const (&args)[N]) {
    Parsed parsed{};
    parsed.result = fw::parse_sim_options(static_cast<int>(N), args, &parsed.options);
    return parsed;
}

}  // namespace

TEST_GROUP(SimOptions){};

TEST(SimOptions, NeedsOnlyAWorldAndDefaultsTheRest) {
    const char* const args[] = {"b21r-sim", "lab.world"};
    const Parsed p = parse(args);
    CHECK(p.result.outcome == fw::ParseOutcome::run);
    STRCMP_EQUAL("lab.world", p.options.world_path);
    CHECK_FALSE(p.options.known_start);
    CHECK(p.options.sensors == fw::SimSensors::both);
    CHECK(p.options.method == fw::NavMethod::best);
    DOUBLES_EQUAL(300.0, p.options.max_time_s, 0.0);
    UNSIGNED_LONGLONGS_EQUAL(1, p.options.seed);
    CHECK_FALSE(p.options.console_stdio);
    CHECK_EQUAL(2, p.options.render_threads);
}

TEST(SimOptions, TakesEveryContractFlag) {
    const char* const args[] = {"b21r-sim", "--known-start", "lab.world", "--config", "c.conf", "--sensors", "sonar",
                                "--method=seed", "--trace", "t.csv", "--max-time", "61.5", "--seed", "42",
                                "--console", "stdio", "--out", "out"};
    const Parsed p = parse(args);
    CHECK(p.result.outcome == fw::ParseOutcome::run);
    CHECK(p.options.known_start);
    STRCMP_EQUAL("c.conf", p.options.config_path);
    CHECK(p.options.sensors == fw::SimSensors::sonar);
    CHECK(p.options.method == fw::NavMethod::seed);
    STRCMP_EQUAL("t.csv", p.options.trace_path);
    DOUBLES_EQUAL(61.5, p.options.max_time_s, 0.0);
    UNSIGNED_LONGLONGS_EQUAL(42, p.options.seed);
    CHECK(p.options.console_stdio);
    STRCMP_EQUAL("out", p.options.out_dir);
}

TEST(SimOptions, AMissingWorldIsAUsageError) {
    const char* const args[] = {"b21r-sim", "--known-start"};
    const Parsed p = parse(args);
    CHECK(p.result.outcome == fw::ParseOutcome::usage_error);
    STRCMP_CONTAINS("missing WORLD", p.result.message);
}

TEST(SimOptions, ABadSensorsValueIsAUsageErrorNamingIt) {
    const char* const args[] = {"b21r-sim", "w", "--sensors", "lidar"};
    const Parsed p = parse(args);
    CHECK(p.result.outcome == fw::ParseOutcome::usage_error);
    STRCMP_CONTAINS("--sensors 'lidar'", p.result.message);
}

TEST(SimOptions, ABadMethodIsAUsageErrorNamingIt) {
    const char* const args[] = {"b21r-sim", "w", "--method", "fast"};
    STRCMP_CONTAINS("--method 'fast'", parse(args).result.message);
}

TEST(SimOptions, ANonPositiveOrNonNumericMaxTimeIsAUsageError) {
    const char* const zero[] = {"b21r-sim", "w", "--max-time", "0"};
    CHECK(parse(zero).result.outcome == fw::ParseOutcome::usage_error);
    const char* const text[] = {"b21r-sim", "w", "--max-time", "1m"};
    STRCMP_CONTAINS("--max-time '1m'", parse(text).result.message);
}

TEST(SimOptions, ANegativeSeedIsAUsageError) {
    const char* const args[] = {"b21r-sim", "w", "--seed", "-3"};
    STRCMP_CONTAINS("--seed '-3'", parse(args).result.message);
}

TEST(SimOptions, AConsoleOtherThanStdioIsAUsageError) {
    const char* const args[] = {"b21r-sim", "w", "--console", "/dev/ttyS1"};
    STRCMP_CONTAINS("--console", parse(args).result.message);
}

TEST(SimOptions, TwoWorldsAreAUsageError) {
    const char* const args[] = {"b21r-sim", "a.world", "b.world"};
    STRCMP_CONTAINS("'b.world'", parse(args).result.message);
}

TEST(SimOptions, HelpAsksForUsage) {
    const char* const args[] = {"b21r-sim", "--help"};
    CHECK(parse(args).result.outcome == fw::ParseOutcome::help);
    STRCMP_CONTAINS("--known-start", fw::sim_usage());
}

TEST(SimOptions, TakesOneOrTwoRenderThreads) {
    const char* const one[] = {"b21r-sim", "lab.world", "--render-threads", "1"};
    const Parsed p = parse(one);
    CHECK(p.result.outcome == fw::ParseOutcome::run);
    CHECK_EQUAL(1, p.options.render_threads);
    const char* const two[] = {"b21r-sim", "lab.world", "--render-threads=2"};
    CHECK_EQUAL(2, parse(two).options.render_threads);
}

TEST(SimOptions, ARenderThreadCountOtherThanOneOrTwoIsAUsageError) {
    for (const char* value : {"0", "3", "2x", "-1"}) {
        const char* const args[] = {"b21r-sim", "lab.world", "--render-threads", value};
        const Parsed p = parse(args);
        CHECK(p.result.outcome == fw::ParseOutcome::usage_error);
        STRCMP_CONTAINS("--render-threads", p.result.message);
    }
}
