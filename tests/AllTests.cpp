// The main of every CppUTest binary. MockSupportPlugin checks and clears the
// mock expectations after each test, so a forgotten expectation fails the
// test and the mocks' own allocations never show as leaks.
#include <CppUTest/CommandLineTestRunner.h>
#include <CppUTest/TestRegistry.h>
#include <CppUTestExt/MockSupportPlugin.h>

int main(int argc, char** argv) {
    MockSupportPlugin mock_plugin;
    TestRegistry::getCurrentRegistry()->installPlugin(&mock_plugin);
    return CommandLineTestRunner::RunAllTests(argc, argv);
}
