// The QApplication of sdof_tests, made before the first test and destroyed after the last.
#include <gtest/gtest.h>

#include <memory>

#include <QApplication>

namespace {

// Widgets and fonts need an application object; the offscreen platform comes from
// the test's environment (fovea_add_test).
class QtEnvironment : public ::testing::Environment {
  public:
    void SetUp() override {
        static int argc = 1;
        static char name[] = "sdof_tests";
        static char* argv[] = {name, nullptr};
        app_ = std::make_unique<QApplication>(argc, argv);
    }
    void TearDown() override { app_.reset(); }

  private:
    std::unique_ptr<QApplication> app_;
};
const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new QtEnvironment);

}  // namespace
