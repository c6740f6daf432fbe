// rFLEX reports (fact sheet section 3.2): frames built by the test-side
// builder (itself checked against hand-computed bytes), decoded by the
// driver's decoder, parsed by the driver's parsers.
#include <CppUTest/TestHarness.h>

#include "rflex/frame.hpp"
#include "rflex/reports.hpp"
#include "unit/drivers/rflex_test_bytes.hpp"

using rflex_test::Bytes;
using rflex_test::hex;
using rflex_test::ReportBuilder;
using rflex_test::to_hex;

namespace {

// The one frame in `wire`, decoded by the driver.
drv::rflex::Frame decode(const Bytes& wire) {
    drv::rflex::FrameDecoder decoder;
    drv::rflex::Frame frame{};
    int frames = 0;
    for (uint8_t b : wire) {
        if (decoder.feed(b) == drv::rflex::FrameDecoder::Event::frame) {
            frame = decoder.frame();
            ++frames;
        }
    }
    LONGS_EQUAL(1, frames);
    CHECK_TRUE(frame.checksum_ok);
    return frame;
}

ReportBuilder mot_report(uint8_t axis, int32_t position, int32_t velocity) {
    ReportBuilder b(2, 0x21);
    b.u32(0).u32(100).u8(axis).s32(position).s32(velocity).u32(0).u32(0);
    return b;
}

const drv::rflex::B21rModel kModel{};

}  // namespace

TEST_GROUP(RflexReports){};

TEST(RflexReports, TheTestBuilderMakesTheHandComputedMotReport) {
    // 02^00^21^19 = 3A; data 64^01^92^58^28^3C = BB; 3A^BB = 81.
    STRCMP_EQUAL(to_hex(hex("1B 02 02 00 21 19 00 00 00 00 00 00 00 64 00 00 01 92 58 00 00 28 3C"
                            " 00 00 00 00 00 00 00 00 81 1B 03")).c_str(),
                 to_hex(mot_report(0, 103000, 10300).wire()).c_str());
}

TEST(RflexReports, TheTestBuilderStuffsA0x1BAsEscNul) {
    // DIO report, address 42, data 001B: 05^01^07^42^1B = 5A.
    ReportBuilder b(5, 1);
    b.u32(0).u8(0x42).u16(0x001B);
    STRCMP_EQUAL(to_hex(hex("1B 02 05 00 01 07 00 00 00 00 42 00 1B 00 5A 1B 03")).c_str(), to_hex(b.wire()).c_str());
}

TEST(RflexReports, ParsesAMotionReport) {
    drv::rflex::MotReport r{};
    CHECK_TRUE(drv::rflex::parse_mot_report(decode(mot_report(1, -35000, -1750).wire()), &r));
    LONGS_EQUAL(100, r.timestamp);
    LONGS_EQUAL(1, r.axis);
    LONGS_EQUAL(-35000, r.position_counts);
    LONGS_EQUAL(-1750, r.velocity_counts_per_s);
}

TEST(RflexReports, RefusesAMotionReportThatIsTooShort) {
    ReportBuilder b(2, 0x21);
    b.u32(0).u32(0).u8(0);
    drv::rflex::MotReport r{};
    CHECK_FALSE(drv::rflex::parse_mot_report(decode(b.wire()), &r));
}

TEST(RflexReports, RefusesAFrameOfAnotherOpcode) {
    drv::rflex::MotReport r{};
    CHECK_FALSE(drv::rflex::parse_mot_report(decode(hex("1B 02 02 00 0A 00 08 1B 03")), &r));
}

TEST(RflexReports, ParsesSystemStatusWithTheB21rBatteryOffset) {
    // battery raw 2280: 22.80 V + 1.2 V = 24.0 V; brake 1. Checksum 09^08^E8^01 = E8.
    const Bytes wire = hex("1B 02 01 00 01 09 00 00 00 00 00 00 08 E8 01 E8 1B 03");
    ReportBuilder b(1, 1);
    b.u32(0).u32(2280).u8(1);
    STRCMP_EQUAL(to_hex(wire).c_str(), to_hex(b.wire()).c_str());
    drv::rflex::SysStatus s{};
    CHECK_TRUE(drv::rflex::parse_sys_status(decode(wire), &s));
    DOUBLES_EQUAL(24.0, drv::rflex::battery_volts(kModel, s.battery_raw), 1e-9);
    CHECK_TRUE(s.brake_engaged);
}

TEST(RflexReports, ParsesSonarRecordsOfThreeBytes) {
    // id 0x11 range 1476, id 0x60 range 738; 04^02^0E = 08, data 11^05^C4^60^02^E2 = 50.
    const Bytes wire = hex("1B 02 04 00 02 0E 00 00 00 00 00 00 00 00 11 05 C4 60 02 E2 58 1B 03");
    ReportBuilder b(4, 2);
    b.u32(0).u32(0).u8(0x11).u16(1476).u8(0x60).u16(738);
    STRCMP_EQUAL(to_hex(wire).c_str(), to_hex(b.wire()).c_str());
    drv::rflex::SonarReport s{};
    CHECK_TRUE(drv::rflex::parse_sonar_report(decode(wire), &s));
    LONGS_EQUAL(2, s.count);
    LONGS_EQUAL(0x11, s.records[0].id);
    LONGS_EQUAL(1476, s.records[0].range_raw);
    LONGS_EQUAL(0x60, s.records[1].id);
    DOUBLES_EQUAL(0.5, drv::rflex::sonar_range_m(kModel, s.records[1].range_raw), 1e-9);
}

TEST(RflexReports, IgnoresATrailingPartialSonarRecord) {
    ReportBuilder b(4, 2);
    b.u32(0).u32(0).u8(0x11).u16(1476).u8(0x12);
    drv::rflex::SonarReport s{};
    CHECK_TRUE(drv::rflex::parse_sonar_report(decode(b.wire()), &s));
    LONGS_EQUAL(1, s.count);
}

TEST(RflexReports, ParsesADioBumpReport) {
    // address 42, data 0005: 05^01^07^42^05 = 44.
    const Bytes wire = hex("1B 02 05 00 01 07 00 00 00 00 42 00 05 44 1B 03");
    drv::rflex::DioReport d{};
    CHECK_TRUE(drv::rflex::parse_dio_report(decode(wire), &d));
    LONGS_EQUAL(0x42, d.address);
    LONGS_EQUAL(2, drv::rflex::bump_panel_of_address(d.address));
    LONGS_EQUAL(0x5, drv::rflex::bump_zones_of_data(d.data));
}

TEST(RflexReports, KnowsTheFourteenBumpAddresses) {
    LONGS_EQUAL(0, drv::rflex::bump_panel_of_address(0x40));
    LONGS_EQUAL(13, drv::rflex::bump_panel_of_address(0x4D));
    LONGS_EQUAL(-1, drv::rflex::bump_panel_of_address(0x4E));
    LONGS_EQUAL(-1, drv::rflex::bump_panel_of_address(0x31));
}

TEST(RflexReports, ParsesAnIrReport) {
    // 1 bank, readings 64 32, reserved 80: 06^01^0E = 09, ^01^64^32^80 = DE.
    const Bytes wire = hex("1B 02 06 00 01 0E 01 00 00 00 00 64 32 00 00 00 00 00 00 80 DE 1B 03");
    drv::rflex::IrReport r{};
    CHECK_TRUE(drv::rflex::parse_ir_report(decode(wire), &r));
    LONGS_EQUAL(1, r.banks);
    LONGS_EQUAL(100, r.readings[0][0]);
    LONGS_EQUAL(50, r.readings[0][1]);
    DOUBLES_EQUAL(0.4, drv::rflex::ir_range_m(kModel, r.readings[0][0]), 1e-9);
    DOUBLES_EQUAL(0.8, drv::rflex::ir_range_m(kModel, r.readings[0][1]), 1e-9);  // 1.6 m clipped
}

TEST(RflexReports, ReadsNoMoreIrBanksThanTheFrameHolds) {
    ReportBuilder b(6, 1);
    b.u8(6);  // claims 6 banks, carries 1
    for (int i = 0; i < 13; ++i) b.u8(uint8_t(i));
    drv::rflex::IrReport r{};
    CHECK_TRUE(drv::rflex::parse_ir_report(decode(b.wire()), &r));
    LONGS_EQUAL(1, r.banks);
}
