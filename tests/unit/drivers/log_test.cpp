// The log ring: timestamped lines, bounded, never blocking, never half a line.
#include <CppUTest/TestHarness.h>

#include <string>

#include "fakes/fake_hal.hpp"
#include "log/log.hpp"

TEST_GROUP(Log) {
    void setup() override {
        fake::clock::reset(12345678);  // 12.345678 s
        fake::log_sink::reset();
        drv::log_reset();
    }
    void teardown() override {
        drv::log_reset();
        fake::log_sink::reset();
    }
    std::string flush_all() {
        (void)drv::log_flush(drv::kLogRing_bytes);
        return fake::log_sink::text();
    }
};

TEST(Log, WritesATimestampedLineWithItsLevel) {
    drv::log_printf(drv::LogLevel::warning, "link: %s", "stale");
    STRCMP_EQUAL("[    12.345678] W link: stale\n", flush_all().c_str());
}

TEST(Log, QueuesUntilFlushed) {
    drv::log_printf(drv::LogLevel::info, "one");
    STRCMP_EQUAL("", fake::log_sink::text().c_str());
    CHECK(drv::log_pending_bytes() > 0);
}

TEST(Log, DiscardsLinesBelowTheLevel) {
    drv::log_set_level(drv::LogLevel::warning);
    drv::log_printf(drv::LogLevel::info, "chatter");
    drv::log_printf(drv::LogLevel::error, "fault");
    STRCMP_CONTAINS("E fault", flush_all().c_str());
    CHECK(flush_all().find("chatter") == std::string::npos);
}

TEST(Log, CutsAnOverlongLineAndSaysSo) {
    drv::log_printf(drv::LogLevel::info, "%s", std::string(500, 'x').c_str());
    const std::string text = flush_all();
    LONGS_EQUAL(drv::kLogLineMax_bytes, text.size());
    STRCMP_CONTAINS("...\n", text.c_str());
}

TEST(Log, KeepsTextWhileTheSinkIsBusyAndSendsItLater) {
    fake::log_sink::set_busy(true);
    drv::log_printf(drv::LogLevel::info, "kept");
    LONGS_EQUAL(0, drv::log_flush(1024));
    fake::log_sink::set_busy(false);
    STRCMP_CONTAINS("kept", flush_all().c_str());
}

TEST(Log, FlushesAtMostTheBytesAskedFor) {
    drv::log_printf(drv::LogLevel::info, "0123456789");
    LONGS_EQUAL(5, drv::log_flush(5));
    LONGS_EQUAL(5, fake::log_sink::text().size());
}

TEST(Log, ResumesAfterAPartialWrite) {
    fake::log_sink::set_capacity(7);
    drv::log_printf(drv::LogLevel::info, "partial");
    for (int i = 0; i < 10; ++i) {
        (void)drv::log_flush(1024);
    }
    STRCMP_EQUAL("[    12.345678] I partial\n", fake::log_sink::text().c_str());
}

TEST(Log, DropsWholeLinesWhenTheRingIsFullAndCountsThem) {
    fake::log_sink::set_busy(true);
    for (int i = 0; i < 200; ++i) {
        drv::log_printf(drv::LogLevel::info, "line %03d %s", i, std::string(40, '.').c_str());
    }
    CHECK(drv::log_dropped_lines() > 0);
    CHECK(drv::log_pending_bytes() <= drv::kLogRing_bytes);
    fake::log_sink::set_busy(false);
    const std::string text = flush_all();
    // Every line that made it is whole: the text is a sequence of full lines.
    LONGS_EQUAL('\n', text.back());
    CHECK(text.find("line 000") != std::string::npos);
}

TEST(Log, NotesHowManyLinesWereLostBeforeTheNextLine) {
    fake::log_sink::set_busy(true);
    for (int i = 0; i < 300; ++i) {
        drv::log_printf(drv::LogLevel::info, "filler %s", std::string(40, '.').c_str());
    }
    const uint32_t dropped = drv::log_dropped_lines();
    fake::log_sink::set_busy(false);
    (void)drv::log_flush(drv::kLogRing_bytes);
    drv::log_printf(drv::LogLevel::info, "after");
    const std::string text = flush_all();
    const std::string note = "(log: " + std::to_string(dropped) + " lines lost, ring full)\n";
    CHECK(text.find(note) != std::string::npos);
    CHECK(text.find(note) < text.find("after"));
}
