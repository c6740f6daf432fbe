// The --config file's syntax checks (the parameter table arrives with the
// parameters; until then every key is unknown).
#include <CppUTest/TestHarness.h>

#include <string>

#include "config_file.hpp"

namespace {
fw::ConfigError check(const std::string& text) { return fw::parse_config_text("robot.conf", text.data(), text.size()); }
}  // namespace

TEST_GROUP(ConfigFile){};

TEST(ConfigFile, AcceptsCommentsAndBlankLines) {
    CHECK_FALSE(check("# B21r defaults\n\n   \t\n# nothing else\n").failed);
}

TEST(ConfigFile, AcceptsAnEmptyFile) { CHECK_FALSE(check("").failed); }

TEST(ConfigFile, RejectsAnUnknownKeyWithFileAndLine) {
    const fw::ConfigError error = check("# comment\n\nvfh.threshold = 70000\n");
    CHECK(error.failed);
    LONGS_EQUAL(3, error.line);
    STRCMP_EQUAL("robot.conf:3: unknown key 'vfh.threshold'", error.message);
}

TEST(ConfigFile, RejectsALineWithoutAnEqualsSign) {
    const fw::ConfigError error = check("speed 0.1\n");
    CHECK(error.failed);
    STRCMP_CONTAINS("robot.conf:1: expected 'key = value'", error.message);
}

TEST(ConfigFile, RejectsAnOverlongLine) {
    const fw::ConfigError error = check("# ok\n" + std::string(300, 'x') + "\n");
    CHECK(error.failed);
    LONGS_EQUAL(2, error.line);
    STRCMP_CONTAINS("line too long", error.message);
}

TEST(ConfigFile, CountsLinesEndingInCrLf) {
    const fw::ConfigError error = check("# a\r\n# b\r\nkey = 1\r\n");
    LONGS_EQUAL(3, error.line);
    STRCMP_CONTAINS("'key'", error.message);
}
