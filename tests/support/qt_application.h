#pragma once
// The QApplication of a Qt test binary, made on first use and never destroyed (tearing
// Qt down in static destructors at exit crashes). QSettings' user scope points to a
// directory of the process's own, removed at exit: what a window saves when it closes
// (dock layout, camera) would otherwise change what the next run opens with, so a
// test of the first-open layout could pass or fail by the runs before it, and tests
// would write into the user's configuration.

#include <unistd.h>

#include <QApplication>
#include <QSettings>
#include <filesystem>
#include <string>
#include <system_error>

namespace fovea::testing {

inline QApplication& qt_application(const char* program) {
    static QApplication* app = [program] {
        namespace fs = std::filesystem;
        static const struct Settings {
            fs::path dir;
            ~Settings() {
                std::error_code ignored;
                fs::remove_all(dir, ignored);
            }
        } settings{fs::temp_directory_path() /
                   ("fovea_test_settings_" + std::to_string(::getpid()))};
        fs::create_directories(settings.dir);
        const QString dir = QString::fromStdString(settings.dir.string());
        QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, dir);
        QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, dir);
        static int argc = 1;
        static std::string name = program;
        static char* argv[] = {name.data(), nullptr};
        return new QApplication(argc, argv);
    }();
    return *app;
}

}  // namespace fovea::testing
